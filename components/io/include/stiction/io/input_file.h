#pragma once

#include <string>

namespace stiction::io {

/// Refuses an input path that exists but is not a regular file, before it is
/// opened: a directory cannot be read, a FIFO would block the command in
/// open() and a device (/dev/zero) would never end. Throws ConfigError
///   "cannot read KIND file 'PATH': is a directory" or
///   "cannot read KIND file 'PATH': not a regular file (a FIFO, socket or device)".
/// A missing path is left to the caller's open(), whose error names it.
void RequireRegularFileIfExists(const std::string& path, const std::string& kind);

}  // namespace stiction::io
