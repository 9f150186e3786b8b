// The identification pipeline on the mismatch joints of config/joints/
// (issue 18; unmodelled_friction.h): excite → fit LuGre → model lane, next to
// the pd and srwnn lanes, on a joint whose friction the fitted model cannot
// represent. The fit must say, through its residual, that the model is worse
// than on the nominal joint; every lane must stay stable. Nothing is asserted
// about which lane wins (README, "Joints the fitted model cannot represent").
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "stiction/cli/identify_commands.h"
#include "stiction/cli/subcommand.h"
#include "stiction/config/config_files.h"
#include "stiction/core/compensator.h"
#include "stiction/core/model_compensator.h"
#include "stiction/core/scenario.h"

namespace stiction::cli {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kConfig = STICTION_CONFIG_DIR;

// Residual RMS of each fit stage, by stage name, as the fitted file reports it.
using StageResiduals = std::map<std::string, double>;

// What `stiction fit --model lugre,stribeck` wrote: the chosen model's
// residuals, the model it chose, and the whole file (with its comments).
struct FitOutcome {
  StageResiduals residuals;
  std::string model;  // friction.model of the fitted file
  std::string text;
};

// What the fitted file's report says (identification::FitAdequacyText).
enum class Verdict { kExplains, kDoesNotExplain, kNotAsserted };

// The report's lines in the fitted file's comments (after "Does the model
// explain the data?").
std::string AdequacyReport(const std::string& text) {
  const std::size_t at = text.find("# Does the model explain the data?\n");
  return at == std::string::npos ? "" : text.substr(at);
}

// The model-selection table's row for `model` in the fitted file's comments
// ("# | lugre | 7 | ..."), or "" if there is none.
std::string SelectionRow(const std::string& text, const std::string& model) {
  const std::string head = "# | " + model + " |";
  const std::size_t at = text.find(head);
  if (at == std::string::npos) return "";
  return text.substr(at, text.find('\n', at) - at);
}

class MismatchPipeline : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("stiction_mismatch_test_" + std::to_string(::getpid())));
    std::filesystem::create_directories(*dir_);
    nominal_ = new FitOutcome(ExciteAndFit("nominal"));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
    delete nominal_;
  }
  static spdlog::logger& Log() {
    static spdlog::logger logger("test", std::make_shared<spdlog::sinks::null_sink_mt>());
    return logger;
  }
  static std::string Dir(const std::string& joint) { return (*dir_ / joint).string(); }
  static std::string JointFile(const std::string& joint) {
    return kConfig + "/joints/" + joint + ".yaml";
  }

  // excite (sweep, presliding) and fit LuGre and Stribeck on
  // config/joints/<joint>.yaml, as the README's commands do; the fit chooses
  // between them (identification::RecommendModel) and writes the chosen one.
  // Checks that both candidates are in the file's model-selection comments.
  // `inertia_kg_m2`: M given to the fit (as from a data sheet) instead of fitted.
  static FitOutcome ExciteAndFit(const std::string& joint,
                                 std::optional<double> inertia_kg_m2 = std::nullopt) {
    ExciteOptions excite;
    excite.joint_file = JointFile(joint);
    excite.out_dir = Dir(joint);
    for (const char* experiment : {"velocity-sweep", "presliding"}) {
      excite.experiment = experiment;
      RunExcite(excite, Log());
    }
    FitCommandOptions fit;
    fit.data_files = {Dir(joint) + "/velocity_sweep.csv", Dir(joint) + "/presliding.csv"};
    fit.model = "lugre,stribeck";
    fit.inertia_kg_m2 = inertia_kg_m2;
    fit.out_file = Dir(joint) + "/fitted.yaml";
    EXPECT_EQ(RunFit(fit, Log()), kExitOk) << joint;
    FitOutcome outcome;
    const YAML::Node file = YAML::LoadFile(fit.out_file);
    for (const YAML::Node& stage : file["fit"]["stages"]) {
      outcome.residuals[stage["name"].as<std::string>()] = stage["residual_rms"].as<double>();
    }
    outcome.model = file["friction"]["model"].as<std::string>();
    std::ifstream in(fit.out_file);
    outcome.text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    // Both fits are reported, with their information criteria, and one is chosen.
    for (const char* model : {"lugre", "stribeck"}) {
      const std::string row = SelectionRow(outcome.text, model);
      std::printf("[ measured ] %s: %s\n", joint.c_str(), row.c_str());
      EXPECT_FALSE(row.empty()) << joint << ": no " << model << " row in\n" << outcome.text;
      EXPECT_EQ(row.find("not fitted"), std::string::npos) << joint << ": " << row;
      EXPECT_EQ(row.find("not usable"), std::string::npos) << joint << ": " << row;
    }
    const std::size_t pick = outcome.text.find("\n# recommended: " + outcome.model);
    EXPECT_NE(pick, std::string::npos) << joint << ": no choice of " << outcome.model << " in\n"
                                       << outcome.text;
    std::printf("[ measured ] %s: chose %s\n", joint.c_str(), outcome.model.c_str());
    const std::string report = AdequacyReport(outcome.text);
    EXPECT_FALSE(report.empty()) << joint << ": no adequacy report in\n" << outcome.text;
    std::printf("[ measured ] %s: %s", joint.c_str(), report.c_str());
    return outcome;
  }

  // The paper's trajectory on `joint` with `compensator`.
  static core::LaneMetrics RunPaperLane(const std::string& joint,
                                        const core::CompensatorParams& compensator) {
    std::vector<config::LeftOutLane> left_out;
    const core::ScenarioParams paper =
        config::LoadScenarioFile(kConfig + "/scenarios/paper.yaml", {}, &left_out);
    core::LaneSpec lane = paper.lanes.front();
    lane.name = "lane";
    lane.compensator = compensator;
    lane.compensator_file.clear();
    lane.joint = config::LoadJointFile(JointFile(joint));
    return core::RunLane(paper, lane).metrics;
  }

  // The whole check for one mismatch joint: the fit's residual grows by at
  // least `min_ratio` in the stage the mismatch shows in, and the pd, model
  // and srwnn lanes on the paper's trajectory stay stable.
  // And the fit's report says whether the model explains the data (`verdict`).
  static void CheckJoint(const std::string& joint, const std::string& stage, double min_ratio,
                         Verdict verdict, std::optional<double> inertia_kg_m2 = std::nullopt,
                         const std::string& static_line_says = "") {
    const FitOutcome fitted = ExciteAndFit(joint, inertia_kg_m2);
    const StageResiduals& mismatch = fitted.residuals;
    const StageResiduals& nominal = nominal_->residuals;
    ASSERT_EQ(mismatch.size(), nominal.size());
    for (const auto& [name, rms] : mismatch) {
      std::printf("[ measured ] %s: stage %s residual RMS %.4g (nominal %.4g, ratio %.3g)\n",
                  joint.c_str(), name.c_str(), rms, nominal.at(name), rms / nominal.at(name));
    }
    ASSERT_TRUE(mismatch.count(stage)) << stage;
    EXPECT_GT(mismatch.at(stage), min_ratio * nominal.at(stage)) << joint << " stage " << stage;
    const std::string report = AdequacyReport(fitted.text);
    if (verdict == Verdict::kDoesNotExplain) {
      EXPECT_THAT(report, HasSubstr("# the fitted " + fitted.model +
                                    " model does NOT explain the data (stage " + stage));
    } else if (verdict == Verdict::kExplains) {
      EXPECT_THAT(report, HasSubstr("# the fitted " + fitted.model + " model explains the data"));
    }
    const std::size_t static_line = report.find("#   static: ");
    ASSERT_NE(static_line, std::string::npos) << report;
    EXPECT_THAT(report.substr(static_line, report.find('\n', static_line) - static_line),
                HasSubstr(static_line_says));

    const std::string compensator_file = Dir(joint) + "/model.yaml";
    std::ofstream(compensator_file)
        << "type: model\n"
           "feedback: {lambda_per_s: 5.0, kv_nm_s_rad: 40.0}\n"
           "inertia_kg_m2: 0.02\n"
        << "observer: " << (fitted.model == "lugre" ? "lugre" : "static") << "\n"
        << "friction_file: fitted.yaml\n";
    const std::map<std::string, core::CompensatorParams> lanes = {
        {"pd", core::CompensatorParams::Of<core::PdCompensator>(core::FeedbackParams{})},
        {"model", config::LoadCompensatorFile(compensator_file)},
        {"srwnn", config::LoadCompensatorFile(kConfig + "/compensators/srwnn.yaml")},
    };
    for (const auto& [name, compensator] : lanes) {
      const core::LaneMetrics m = RunPaperLane(joint, compensator);
      std::printf("%s: lane %s peak error %.4g rad, peak torque %.4g N·m\n", joint.c_str(),
                  name.c_str(), m.peak_error_rad, m.peak_torque_nm);
      // Stable: finite, and the error stays below the trajectory's amplitude
      // (0.05 rad) and the torque below the drive's limit.
      EXPECT_TRUE(std::isfinite(m.peak_error_rad) && std::isfinite(m.rms_error_rad)) << name;
      EXPECT_LT(m.peak_error_rad, 0.05) << name;
      EXPECT_LT(m.peak_torque_nm, 10.0) << name;
      EXPECT_EQ(m.saturated_cycles, 0u) << name;
      EXPECT_EQ(m.rejected_inputs, 0u) << name;
    }
  }

  static std::filesystem::path* dir_;
  static FitOutcome* nominal_;
};
std::filesystem::path* MismatchPipeline::dir_ = nullptr;
FitOutcome* MismatchPipeline::nominal_ = nullptr;

TEST_F(MismatchPipeline, NominalJointFitSaysTheModelExplainsTheData) {
  const std::string report = AdequacyReport(nominal_->text);
  EXPECT_THAT(report, HasSubstr("# the fitted lugre model explains the data"));
  EXPECT_THAT(report, Not(HasSubstr("NOT")));
}

TEST_F(MismatchPipeline, AsymmetricJointFitsWorseAndEveryLaneStaysStable) {
  // The sweep's fit takes the direction offset as a load; the presliding run,
  // which goes both ways, cannot be simulated (49 % of its excursion).
  CheckJoint("asymmetric", "dynamic", 2.0, Verdict::kDoesNotExplain);
}

TEST_F(MismatchPipeline, RippleJointFitsWorseAndEveryLaneStaysStable) {
  // The sweep's plateau means carry the ripple (ripple.yaml has encoder noise:
  // without it the fit takes no plateau as steady).
  CheckJoint("ripple", "static", 2.0, Verdict::kDoesNotExplain);
}

TEST_F(MismatchPipeline, GmsJointFitsWorseAndEveryLaneStaysStable) {
  // With M fitted too, LuGre on GMS presliding drives M to 0 and the fit
  // refuses the result ("absurd estimate: inertia_kg_m2"); with M given it
  // fits, and the presliding residual shows the mismatch.
  CheckJoint("gms", "dynamic", 2.0, Verdict::kDoesNotExplain, 0.02);
}

TEST_F(MismatchPipeline, ThermalJointFitsWorseAndEveryLaneStaysStable) {
  // The sweep's warm-up leaves a residual far above the noise floor, but
  // under 1 % of Fc: the report says a systematic error remains and that the
  // model explains the map (not asserted: the criterion's fraction decides).
  CheckJoint("thermal", "static", 2.0, Verdict::kNotAsserted, std::nullopt,
             "a systematic error remains");
}

}  // namespace
}  // namespace stiction::cli
