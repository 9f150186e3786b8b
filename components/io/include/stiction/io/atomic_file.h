#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace stiction::io {

/// Writes a file so that no reader ever sees it half written: the content goes
/// to PATH.partial, and Commit() flushes, closes and renames it into place. A
/// writer destroyed without Commit() (an error, an exception) removes the
/// partial file. Throws std::runtime_error naming the path on any I/O error.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  /// Appends `text` (buffered; errors surface in Commit()).
  void Write(std::string_view text) { std::fwrite(text.data(), 1, text.size(), file_); }
  void Commit();

 private:
  std::string path_;
  std::string partial_path_;
  std::FILE* file_{nullptr};
};

}  // namespace stiction::io
