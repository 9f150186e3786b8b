// One hour simulated in process with the SRWNN (issue 6, "long run"): the
// paper's sine on the nominal joint with encoder quantisation and noise, and a
// load disturbance that changes every ten minutes (powder brake on and off,
// constant offsets). Per minute: the peak weight norm and the peak tracking
// error; over the hour: the process's resident memory. Streamed through
// RunOptions::on_sample, nothing is kept per cycle.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "stiction/config/config_files.h"
#include "stiction/core/scenario.h"

namespace stiction::core {
namespace {

const std::string kConfig = STICTION_CONFIG_DIR;

constexpr std::size_t kMinutes = 60;
constexpr std::uint64_t kCyclesPerMinute = 60000;  // 1 ms servo period

// Resident set size of this process [bytes] (/proc/self/statm, 2nd field).
double ResidentBytes() {
  std::ifstream in("/proc/self/statm");
  double size_pages = 0.0;
  double resident_pages = 0.0;
  in >> size_pages >> resident_pages;
  return resident_pages * static_cast<double>(sysconf(_SC_PAGESIZE));
}

std::string LongRunScenario() {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("stiction_long_run_" + std::to_string(getpid()) + ".yaml"))
                               .string();
  std::ofstream(path) << "name: long-run\n"
                         "servo_period_s: 0.001\n"
                         "duration_s: 3600.0\n"
                         "steady_state_from_s: 60.0\n"
                         "seed: 11\n"
                         "joint: "
                      << kConfig
                      << "/joints/nominal.yaml\n"
                         "encoder: {counts_per_rev: 262144, noise_std_rad: 2.0e-6}\n"
                         "load:\n"
                         "  brake_smoothing_rad_s: 0.001\n"
                         "  steps:\n"
                         "    - {at_s: 600.0, brake_nm: 0.4}\n"
                         "    - {at_s: 1200.0, constant_nm: 0.2}\n"
                         "    - {at_s: 1800.0, constant_nm: -0.2, brake_nm: 0.4}\n"
                         "    - {at_s: 2400.0}\n"
                         "    - {at_s: 3000.0, brake_nm: 0.4}\n"
                         "trajectory: {type: sine, amplitude_rad: 0.05, period_s: 6.0}\n"
                         "lanes:\n"
                         "  - name: srwnn\n"
                         "    compensator: "
                      << kConfig << "/compensators/srwnn_paper.yaml\n";
  return path;
}

TEST(LongRun, SrwnnHourUnderNoiseAndLoadStaysBoundedWithFlatMemory) {
  const std::string path = LongRunScenario();
  const ScenarioParams scenario = config::LoadScenarioFile(path);
  std::filesystem::remove(path);
  ASSERT_EQ(scenario.Cycles(), kMinutes * kCyclesPerMinute);

  std::array<double, kMinutes> peak_weight_norm{};
  std::array<double, kMinutes> peak_error_rad{};
  bool finite = true;
  double rss_after_first_minute = 0.0;
  RunOptions options;
  options.on_sample = [&](const LaneSample& s) {
    const std::size_t minute = static_cast<std::size_t>(s.cycle / kCyclesPerMinute);
    peak_weight_norm[minute] = std::max(peak_weight_norm[minute], s.weight_norm);
    peak_error_rad[minute] = std::max(peak_error_rad[minute], std::abs(s.tracking_error_rad));
    finite = finite && std::isfinite(s.tracking_error_rad) && std::isfinite(s.weight_norm) &&
             std::isfinite(s.commanded_torque_nm);
    if (s.cycle == kCyclesPerMinute - 1) rss_after_first_minute = ResidentBytes();
  };
  const LaneResult result = RunLane(scenario, scenario.lanes[0], options);
  const double rss_end = ResidentBytes();

  EXPECT_TRUE(finite);
  EXPECT_EQ(result.metrics.cycles, scenario.Cycles());
  EXPECT_EQ(result.metrics.rejected_inputs, 0u);
  for (std::size_t m = 0; m < kMinutes; m += 10) {
    std::printf("[ measured ] minutes %2zu-%2zu: max |W| %.3f, peak |e| %.3e rad\n", m, m + 9,
                *std::max_element(peak_weight_norm.begin() + m, peak_weight_norm.begin() + m + 10),
                *std::max_element(peak_error_rad.begin() + m, peak_error_rad.begin() + m + 10));
  }
  std::printf("[ measured ] RSS after the first minute %.0f kB, at the end %.0f kB\n",
              rss_after_first_minute / 1024.0, rss_end / 1024.0);

  // Weights bounded: under the projection bound of srwnn_paper.yaml (20 N·m),
  // and the last minute's peak not above the first twenty minutes' (which
  // saw the same brake) by more than 10 %: no slow drift of the weights.
  const double early_weight =
      *std::max_element(peak_weight_norm.begin(), peak_weight_norm.begin() + 20);
  for (std::size_t m = 0; m < kMinutes; ++m) {
    EXPECT_LE(peak_weight_norm[m], 20.0) << "minute " << m;
  }
  EXPECT_LE(peak_weight_norm.back(), 1.1 * early_weight);
  // Error bounded: after the first minute (the weights start at zero), every
  // minute's peak error stays below 1.5e-3 rad, under a third of the PD-type
  // law's peak on this joint without any disturbance (4.85e-3 rad); measured
  // 2.8e-4 rad without the brake, 6.1e-4 rad with it.
  for (std::size_t m = 1; m < kMinutes; ++m) {
    EXPECT_LT(peak_error_rad[m], 1.5e-3) << "minute " << m;
  }
  // The last minute (brake on) is no worse than the minutes after the first
  // brake step (10-20 min) by more than 20 %: no slow degradation.
  const double brake_error =
      *std::max_element(peak_error_rad.begin() + 11, peak_error_rad.begin() + 20);
  EXPECT_LE(peak_error_rad.back(), 1.2 * brake_error);
  // Memory flat: nothing grows with the run length (margin: 256 kB).
  EXPECT_LE(rss_end - rss_after_first_minute, 256.0 * 1024.0);
}

}  // namespace
}  // namespace stiction::core
