#include "stiction/dds/loop_timing.h"

#include <algorithm>

#include "stiction/io/atomic_file.h"

namespace stiction::dds {

LoopTimingLog::LoopTimingLog(std::vector<std::string> columns, std::size_t rows)
    : columns_(std::move(columns)) {
  sequences_.reserve(rows);
  stamps_ns_.reserve(rows * columns_.size());
}

void LoopTimingLog::Add(std::uint64_t sequence,
                        std::initializer_list<std::int64_t> stamps_ns) noexcept {
  if (columns_.empty() || sequences_.size() == sequences_.capacity()) return;
  sequences_.push_back(sequence);
  const std::size_t n = std::min(stamps_ns.size(), columns_.size());
  stamps_ns_.insert(stamps_ns_.end(), stamps_ns.begin(), stamps_ns.begin() + n);
  stamps_ns_.resize(stamps_ns_.size() + (columns_.size() - n), 0);
}

void LoopTimingLog::Write(const std::string& path) const {
  io::AtomicFileWriter csv(path);
  std::string line = "sequence";
  for (const std::string& c : columns_) line += "," + c;
  line += "\n";
  csv.Write(line);
  for (std::size_t r = 0; r < sequences_.size(); ++r) {
    line = std::to_string(sequences_[r]);
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      line += ",";
      line += std::to_string(stamps_ns_[r * columns_.size() + c]);
    }
    line += "\n";
    csv.Write(line);
  }
  csv.Commit();
}

std::string JointTimingCsv(const std::string& dir, const std::string& lane) {
  return dir + "/" + lane + ".joint_timing.csv";
}
std::string ControlTimingCsv(const std::string& dir, const std::string& lane) {
  return dir + "/" + lane + ".control_timing.csv";
}

}  // namespace stiction::dds
