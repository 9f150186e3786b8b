#include "stiction/io/input_file.h"

#include <filesystem>
#include <system_error>

#include "stiction/core/errors.h"

namespace stiction::io {

void RequireRegularFileIfExists(const std::string& path, const std::string& kind) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status) || std::filesystem::is_regular_file(status)) return;
  const std::string what = "cannot read " + kind + " file '" + path + "': ";
  if (std::filesystem::is_directory(status)) throw core::ConfigError(what + "is a directory");
  throw core::ConfigError(what + "not a regular file (a FIFO, socket or device)");
}

}  // namespace stiction::io
