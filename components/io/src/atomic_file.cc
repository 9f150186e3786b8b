#include "stiction/io/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace stiction::io {

AtomicFileWriter::AtomicFileWriter(std::string path)
    : path_(std::move(path)), partial_path_(path_ + ".partial") {
  file_ = std::fopen(partial_path_.c_str(), "wb");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot write '" + partial_path_ + "': " + std::strerror(errno));
  }
}

AtomicFileWriter::~AtomicFileWriter() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::remove(partial_path_.c_str());
  }
}

void AtomicFileWriter::Commit() {
  const bool ok = std::fflush(file_) == 0 && !std::ferror(file_);
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed || std::rename(partial_path_.c_str(), path_.c_str()) != 0) {
    std::remove(partial_path_.c_str());
    throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
  }
}

}  // namespace stiction::io
