// libFuzzer target: arbitrary bytes as a CSV file, through the strict lane
// CSV reader the fits use (identification::ReadLaneCsv) and the generic
// numeric table reader (io::ReadCsvTable). Each must return data that keeps
// its documented guarantees or throw core::ConfigError.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_input_file.h"
#include "stiction/core/errors.h"
#include "stiction/identification/recording.h"
#include "stiction/io/csv_table.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static stiction::fuzz::FuzzInputFile file("lane.csv");
  const std::string& path = file.Write(data, size);
  try {
    const stiction::identification::Recording r = stiction::identification::ReadLaneCsv(path);
    // What a successful read promises: enough samples, all finite, time
    // strictly increasing, every column as long as time.
    if (r.size() < stiction::identification::CsvReadOptions{}.min_samples) std::abort();
    for (std::size_t i = 0; i < r.size(); ++i) {
      for (const auto* column :
           {&r.time_s, &r.desired_position_rad, &r.desired_velocity_rad_s,
            &r.desired_acceleration_rad_s2, &r.measured_position_rad, &r.applied_torque_nm}) {
        if (column->size() != r.size() || !std::isfinite((*column)[i])) std::abort();
      }
      if (i > 0 && !(r.time_s[i] > r.time_s[i - 1])) std::abort();
    }
  } catch (const stiction::core::ConfigError&) {
  }
  try {
    const stiction::io::CsvTable table = stiction::io::ReadCsvTable(path);
    for (const auto& row : table.rows) {
      if (row.size() != table.columns.size()) std::abort();
    }
  } catch (const stiction::core::ConfigError&) {
  }
  return 0;
}
