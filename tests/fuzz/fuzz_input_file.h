#pragma once

// The fuzz targets feed the project's file loaders (which take paths) through
// a real file: one per process in /dev/shm (tmpfs, so no disk I/O per input),
// rewritten for every input and removed at exit.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace stiction::fuzz {

class FuzzInputFile {
 public:
  explicit FuzzInputFile(const std::string& name)
      : path_(Directory() + "/stiction_fuzz_" + std::to_string(::getpid()) + "_" + name) {}
  ~FuzzInputFile() { std::remove(path_.c_str()); }
  FuzzInputFile(const FuzzInputFile&) = delete;
  FuzzInputFile& operator=(const FuzzInputFile&) = delete;

  /// Replaces the file's content with `data` and returns its path.
  const std::string& Write(const std::uint8_t* data, std::size_t size) {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (!out) std::abort();  // the harness itself failed, not the code under test
    return path_;
  }

 private:
  static std::string Directory() {
    if (::access("/dev/shm", W_OK) == 0) return "/dev/shm";
    const char* tmp = std::getenv("TMPDIR");
    return tmp != nullptr ? tmp : "/tmp";
  }
  std::string path_;
};

}  // namespace stiction::fuzz
