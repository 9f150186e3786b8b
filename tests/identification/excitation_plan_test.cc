// `stiction excite --plan`: the identification experiments as CSVs for a real
// drive, met to the drive's limits, and the README beside them.
#include "stiction/identification/excitation_plan.h"

#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "stiction/cli/identify_commands.h"
#include "stiction/config/config_files.h"
#include "stiction/core/errors.h"
#include "stiction/io/csv_table.h"

namespace stiction::identification {
namespace {

const std::string kConfig = STICTION_CONFIG_DIR;

struct Shipped {
  core::VelocitySweepProfile sweep;
  core::TorqueProfileParams presliding;
};

Shipped Load() {
  const std::string dir = kConfig + "/scenarios/identification/";
  return {config::LoadScenarioFile(dir + "velocity_sweep.yaml").trajectory.sweep,
          config::LoadScenarioFile(dir + "presliding.yaml")
              .lanes.front()
              .compensator.Get<core::TorqueProfileCompensator>()};
}

io::CsvTable Table(const std::string& text, const std::string& name) {
  const std::string path =
      (std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".csv"))
          .string();
  {
    std::ofstream out(path);
    out << text;
  }
  io::CsvTable table = io::ReadCsvTable(path);
  std::filesystem::remove(path);
  return table;
}

double PeakAbs(const io::CsvTable& t, const std::string& column) {
  const std::size_t c = t.Column(column);
  double peak = 0.0;
  for (const std::vector<double>& row : t.rows) peak = std::max(peak, std::abs(row[c]));
  return peak;
}

TEST(PlanExcitation, WithoutLimitsIsTheShippedExperimentSampledAtOneKilohertz) {
  const Shipped shipped = Load();
  const ExcitationPlan plan = PlanExcitation(shipped.sweep, shipped.presliding, {});
  EXPECT_TRUE(plan.adjustments.empty());
  const io::CsvTable sweep = Table(SweepReferenceCsv(plan), "plan_sweep");
  ASSERT_EQ(sweep.columns, (std::vector<std::string>{"time_s", "position_rad", "velocity_rad_s",
                                                     "acceleration_rad_s2"}));
  EXPECT_EQ(sweep.rows.size(),
            static_cast<std::size_t>(std::floor(shipped.sweep.Duration() * 1000.0 + 1e-9)) + 1);
  EXPECT_DOUBLE_EQ(sweep.rows[1][0] - sweep.rows[0][0], 1e-3);
  EXPECT_NEAR(PeakAbs(sweep, "velocity_rad_s"), shipped.sweep.max_speed_rad_s, 1e-9);
  EXPECT_NEAR(PeakAbs(sweep, "acceleration_rad_s2"), shipped.sweep.max_acceleration_rad_s2, 1e-9);
  // Forward then backward at each speed: it ends where it started.
  EXPECT_NEAR(sweep.rows.back()[1], 0.0, 1e-6);
  const io::CsvTable torque = Table(PreslidingTorqueCsv(plan), "plan_torque");
  ASSERT_EQ(torque.columns, (std::vector<std::string>{"time_s", "torque_nm"}));
  EXPECT_NEAR(PeakAbs(torque, "torque_nm"), shipped.presliding.peak_torque_nm, 1e-9);
  EXPECT_EQ(torque.rows.front()[1], 0.0);
  EXPECT_EQ(torque.rows.back()[1], 0.0);
}

TEST(PlanExcitation, MeetsTheDrivesSpeedTorqueAndDurationLimits) {
  const Shipped shipped = Load();
  ExcitationLimits limits;
  limits.max_speed_rad_s = 0.5;
  limits.max_torque_nm = 0.4;
  limits.duration_s = 60.0;
  const ExcitationPlan plan = PlanExcitation(shipped.sweep, shipped.presliding, limits);
  EXPECT_LE(plan.sweep.Duration(), 60.0);
  EXPECT_GT(plan.sweep.Duration(), 30.0);  // thinned, not emptied
  const io::CsvTable sweep = Table(SweepReferenceCsv(plan), "plan_sweep_limited");
  EXPECT_NEAR(PeakAbs(sweep, "velocity_rad_s"), 0.5, 1e-9);
  const io::CsvTable torque = Table(PreslidingTorqueCsv(plan), "plan_torque_limited");
  EXPECT_NEAR(PeakAbs(torque, "torque_nm"), 0.4, 1e-9);
  EXPECT_DOUBLE_EQ(plan.presliding.step_torque_nm, 0.2);
  EXPECT_EQ(plan.adjustments.size(), 3u);  // speed, torque, sweep length
  const std::string readme = ExcitationReadme(plan);
  EXPECT_NE(readme.find("Adjusted to the limits given"), std::string::npos);
  EXPECT_NE(readme.find("ramps to +/-0.4 N·m"), std::string::npos) << readme;
}

TEST(PlanExcitation, ADurationThatNoSweepFitsIsAnError) {
  const Shipped shipped = Load();
  ExcitationLimits limits;
  limits.duration_s = 1.0;
  try {
    PlanExcitation(shipped.sweep, shipped.presliding, limits);
    FAIL() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("duration_s = 1: the shortest sweep (", 0), 0u)
        << e.what();
  }
  limits.duration_s = 0.0;
  EXPECT_THROW(PlanExcitation(shipped.sweep, shipped.presliding, limits), core::ConfigError);
}

TEST(ExperimentThatIdentifies, NamesTheSweepForStaticAndPreslidingForDynamicParameters) {
  for (const char* p : {"coulomb_nm", "static_nm", "stribeck_velocity_rad_s", "sigma2_nm_s_rad"}) {
    EXPECT_EQ(ExperimentThatIdentifies(p).rfind("a velocity sweep", 0), 0u) << p;
  }
  for (const char* p : {"sigma0_nm_rad", "sigma1_nm_s_rad", "inertia_kg_m2"}) {
    EXPECT_EQ(ExperimentThatIdentifies(p).rfind("a presliding run", 0), 0u) << p;
  }
  EXPECT_EQ(ExperimentThatIdentifies("gravity_nm"), "");
}

TEST(ExcitePlan, WritesTheTwoCsvsAndAReadmeSayingWhatToRecord) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("stiction_excite_plan_test_" + std::to_string(::getpid()));
  cli::ExciteOptions options;
  options.plan = true;
  options.out_dir = dir.string();
  options.max_torque_nm = 0.5;
  spdlog::logger log("test", std::make_shared<spdlog::sinks::null_sink_mt>());
  cli::RunExcite(options, log);
  for (const char* name : {"velocity_sweep_reference.csv", "presliding_torque.csv", "README.txt"}) {
    EXPECT_GT(std::filesystem::file_size(dir / name), 100u) << name;
  }
  std::ifstream in(dir / "README.txt");
  std::stringstream readme;
  readme << in.rdbuf();
  EXPECT_NE(readme.str().find("at 1 kHz or faster"), std::string::npos);
  EXPECT_NE(readme.str().find("the encoder position"), std::string::npos);
  EXPECT_NE(readme.str().find("the torque actually applied"), std::string::npos);
  EXPECT_NE(readme.str().find("peak torque 0.5 N·m"), std::string::npos);
  std::filesystem::remove_all(dir);
  // The speed and duration limits only shape a plan (the torque also caps a
  // simulated presliding run).
  cli::ExciteOptions run;
  run.max_speed_rad_s = 1.0;
  try {
    cli::RunExcite(run, log);
    FAIL() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_STREQ(e.what(), "--max-speed-rad-s and --duration-s shape the --plan: give --plan");
  }
}

}  // namespace
}  // namespace stiction::identification
