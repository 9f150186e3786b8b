#pragma once

#include "stiction/config/compensator_registry.h"
#include "stiction/config/strict_yaml.h"
#include "stiction/core/compensator.h"
#include "stiction/core/friction.h"

namespace stiction::config {

/// The section readers that the config files share, on the one strict reader
/// (strict_yaml.h). Each reads its keys and finishes its map; values are
/// validated by the caller (the loaders of config.h), where a validation
/// error is reported at its key's line.

/// A compensator's `feedback:` section (lambda_per_s, kv_nm_s_rad,
/// error_rate_filter_hz).
core::FeedbackParams ReadFeedback(StrictMap map);
/// A `friction:` section (a joint's, a fitted file's or a model lane's).
core::FrictionParams ReadFriction(StrictMap map);
/// A compensator map (a config/compensators/*.yaml root, or a lane's inline
/// `compensator:`): `type:` picks the registered kind, whose reader reads the rest.
core::CompensatorParams ReadCompensator(StrictMap map);

}  // namespace stiction::config
