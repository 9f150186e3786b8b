// Model selection on the same data: the table compares the models, and the
// recommendation follows BIC on the sweep map and prefers LuGre when its
// dynamic stage is usable.
#include "stiction/identification/model_selection.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "stiction/config/config_files.h"
#include "stiction/core/errors.h"
#include "stiction/identification/experiments.h"

namespace stiction::identification {
namespace {

const std::string kConfig = STICTION_CONFIG_DIR;

std::vector<Recording> NominalData(bool with_presliding) {
  const core::JointParams joint = config::LoadJointFile(kConfig + "/joints/nominal.yaml");
  std::vector<core::LaneSample> sweep;
  std::vector<core::LaneSample> presliding;
  VelocitySweepParams sweep_params;
  sweep_params.profile.min_speed_rad_s = 3e-3;
  RunVelocitySweep(joint, sweep_params, 1, [&](const core::LaneSample& s) { sweep.push_back(s); });
  std::vector<Recording> data = {RecordingFromSamples(sweep, "sweep")};
  if (with_presliding) {
    RunPresliding(joint, PreslidingParams{}, 1,
                  [&](const core::LaneSample& s) { presliding.push_back(s); });
    data.push_back(RecordingFromSamples(presliding, "presliding"));
  }
  return data;
}

std::vector<Candidate> FitAll(const std::vector<Recording>& data) {
  std::vector<Candidate> candidates;
  for (core::FrictionModelType model :
       {core::FrictionModelType::kCoulombViscous, core::FrictionModelType::kStribeck,
        core::FrictionModelType::kLuGre}) {
    Candidate c;
    c.model = model;
    FitOptions options;
    options.model = model;
    options.simulation_substeps = 10;  // the nominal joint's own discretisation
    options.richardson_extrapolation = false;
    try {
      c.result = FitFriction(data, options);
      c.fitted = true;
    } catch (const core::ConfigError& e) {
      c.why_not = e.what();
    }
    candidates.push_back(c);
  }
  return candidates;
}

TEST(ModelSelection, WithPreslidingDataLuGreIsRecommendedAndTheTableHasEveryModel) {
  const std::vector<Candidate> candidates = FitAll(NominalData(true));
  const Recommendation pick = RecommendModel(candidates);
  EXPECT_EQ(candidates[pick.index].model, core::FrictionModelType::kLuGre);
  EXPECT_NE(pick.reason.find("it alone also models the presliding"), std::string::npos);
  const std::string table = ModelSelectionTable(candidates);
  EXPECT_NE(table.find("| coulomb-viscous | 2 | "), std::string::npos) << table;
  EXPECT_NE(table.find("| stribeck | 4 | "), std::string::npos) << table;
  EXPECT_NE(table.find("| lugre | 7 | "), std::string::npos) << table;
  EXPECT_NE(table.find("sigma0_nm_rad 2000 ± "), std::string::npos) << table;
}

TEST(ModelSelection, FromTheSweepAloneStribeckBeatsCoulombViscousAndLuGreSaysWhyNot) {
  const std::vector<Candidate> candidates = FitAll(NominalData(false));
  ASSERT_FALSE(candidates[2].fitted);
  const Recommendation pick = RecommendModel(candidates);
  EXPECT_EQ(candidates[pick.index].model, core::FrictionModelType::kStribeck);
  EXPECT_EQ(pick.reason.rfind("stribeck has the lowest BIC on the sweep map", 0), 0u)
      << pick.reason;
  EXPECT_NE(ModelSelectionTable(candidates)
                .find("| lugre | — | — | — | — | — | not fitted: the "
                      "lugre fit needs presliding or trajectory data"),
            std::string::npos);
}

TEST(ModelSelection, ARicherModelMustWinByMoreThanTwoInBic) {
  std::vector<Candidate> candidates = FitAll(NominalData(false));
  candidates.pop_back();
  // Stribeck's BIC made only 1 better than Coulomb-viscous's: the simpler wins.
  candidates[1].result.stages[0].bic = candidates[0].result.stages[0].bic - 1.0;
  EXPECT_EQ(RecommendModel(candidates).index, 0u);
  candidates[1].result.stages[0].bic = candidates[0].result.stages[0].bic - 3.0;
  EXPECT_EQ(RecommendModel(candidates).index, 1u);
  for (Candidate& c : candidates) c.result.usable = false;
  EXPECT_THROW(RecommendModel(candidates), std::invalid_argument);
}

}  // namespace
}  // namespace stiction::identification
