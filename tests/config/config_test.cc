// Tests of the strict YAML loaders (stiction/config/config_files.h): every bad input
// gives one line naming the file, the line, the key, the value and the
// violated constraint; the shipped config files load to the documented values.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "stiction/config/compensator_registry.h"
#include "stiction/config/config_files.h"
#include "stiction/core/errors.h"
#include "stiction/core/model_compensator.h"
#include "stiction/core/srwnn.h"
#include "stiction/core/trajectory.h"
#include "temp_dir.h"

namespace stiction::config {
namespace {

using namespace ::stiction::core;  // NOLINT: the params structs the files are read into

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kConfigDir = STICTION_CONFIG_DIR;
const std::string kDataDir = STICTION_TEST_DATA_DIR;

// The nominal joint without comments, so that line numbers are easy to read:
// line 1 inertia, line 3 `friction:`, line 9 static_nm.
constexpr const char* kJoint =
    "inertia_kg_m2: 0.02\n"               // 1
    "torque_limit_nm: 10.0\n"             // 2
    "friction:\n"                         // 3
    "  model: lugre\n"                    // 4
    "  sigma0_nm_rad: 2000.0\n"           // 5
    "  sigma1_nm_s_rad: 2.0\n"            // 6
    "  sigma2_nm_s_rad: 0.3\n"            // 7
    "  coulomb_nm: 0.85\n"                // 8
    "  static_nm: 1.2\n"                  // 9
    "  stribeck_velocity_rad_s: 0.01\n";  // 10

// The paper's SRWNN with two inputs (2 × 2 wavelet nodes).
constexpr const char* kSrwnn =
    "type: srwnn\n"                                // 1
    "feedback:\n"                                  // 2
    "  lambda_per_s: 5.0\n"                        // 3
    "  kv_nm_s_rad: 40.0\n"                        // 4
    "network:\n"                                   // 5
    "  inputs: [e, e_dot]\n"                       // 6
    "  input_scale: [0.005, 0.05]\n"               // 7
    "  product_nodes: 2\n"                         // 8
    "  translation: [[0.0, 0.0], [0.0, 0.0]]\n"    // 9
    "  dilation: [[5.0, 5.0], [5.0, 5.0]]\n"       // 10
    "  self_feedback: [[0.1, 0.1], [0.1, 0.1]]\n"  // 11
    "adaptation:\n"                                // 12
    "  learning_rate: 1300.0\n";                   // 13

// A 7 s paper scenario referring to the shipped joint and PD files by
// absolute path: line 2 servo period, line 9 `lanes:`, line 10 first lane.
std::string ScenarioYaml() {
  return "name: inline\n"           // 1
         "servo_period_s: 0.001\n"  // 2
         "duration_s: 7.0\n"        // 3
         "joint: " +
         kConfigDir +
         "/joints/nominal.yaml\n"   // 4
         "trajectory:\n"            // 5
         "  type: sine\n"           // 6
         "  amplitude_rad: 0.05\n"  // 7
         "  period_s: 6.0\n"        // 8
         "lanes:\n"                 // 9
         "  - name: pd\n"           // 10
         "    compensator: " +
         kConfigDir + "/compensators/pd.yaml\n";  // 11
}

// `text` with the one occurrence of `from` replaced by `to`.
std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos) {
    ADD_FAILURE() << "'" << from << "' must occur exactly once in:\n" << text;
    return text;
  }
  return text.replace(at, from.size(), to);
}

// Each test writes its YAML into a fresh directory, removed afterwards.
class Config : public ::stiction::test_support::TempDirTest {};

// The ConfigError message of `load(path)`, or a failure if nothing is thrown.
template <typename Loader>
std::string ErrorOf(Loader load, const std::string& path) {
  try {
    load(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " loaded without an error";
  return "";
}

std::string JointError(const std::string& path) {
  return ErrorOf([](const std::string& p) { LoadJointFile(p); }, path);
}
std::string CompensatorError(const std::string& path) {
  return ErrorOf([](const std::string& p) { LoadCompensatorFile(p); }, path);
}
std::string ScenarioError(const std::string& path) {
  return ErrorOf([](const std::string& p) { LoadScenarioFile(p); }, path);
}

// ---- the inline bases are themselves valid ---------------------------------

TEST_F(Config, InlineBasesLoad) {
  const JointParams joint = LoadJointFile(Write("joint.yaml", kJoint));
  EXPECT_DOUBLE_EQ(joint.friction.static_nm, 1.2);
  const CompensatorParams srwnn = LoadCompensatorFile(Write("srwnn.yaml", kSrwnn));
  EXPECT_EQ(srwnn.type, "srwnn");
  EXPECT_EQ(srwnn.Get<SrwnnCompensator>().network.inputs,
            (std::vector<NetworkInput>{NetworkInput::kError, NetworkInput::kErrorRate}));
  EXPECT_EQ(srwnn.Get<SrwnnCompensator>().network.self_feedback,
            (std::vector<double>{0.1, 0.1, 0.1, 0.1}));
  const ScenarioParams scenario = LoadScenarioFile(Write("scenario.yaml", ScenarioYaml()));
  EXPECT_DOUBLE_EQ(scenario.duration_s, 7.0);
  EXPECT_DOUBLE_EQ(scenario.SteadyStateFrom(), 6.0);
}

// ---- keys -----------------------------------------------------------------

TEST_F(Config, RejectsUnknownTopLevelKey) {
  const std::string path = Write("j.yaml", std::string(kJoint) + "inertia_kgm2: 0.02\n");
  EXPECT_EQ(JointError(path), path + ":11: unknown key inertia_kgm2");
}

TEST_F(Config, RejectsUnknownNestedKey) {
  const std::string path =
      Write("j.yaml", Replace(kJoint, "  sigma2_nm_s_rad: 0.3\n",
                              "  sigma2_nm_s_rad: 0.3\n  sigma3_nm_s_rad: 0.1\n"));
  EXPECT_EQ(JointError(path), path + ":8: unknown key friction.sigma3_nm_s_rad");
}

TEST_F(Config, RejectsUnknownKeyInScenarioLane) {
  const std::string path =
      Write("s.yaml", Replace(ScenarioYaml(), "  - name: pd\n", "  - name: pd\n    colour: red\n"));
  EXPECT_EQ(ScenarioError(path), path + ":11: unknown key lanes[0].colour");
}

// A misspelt required key is named as the unknown key it is, with the one it
// was probably meant to be, rather than as the required key that is missing.
TEST_F(Config, NamesAMisspeltRequiredKeyAndWhatItMeant) {
  const std::string path =
      Write("c.yaml", "type: pd\nfeedback:\n  lambda_per_s: 5.0\n  kv_nm_s_rd: 40.0\n");
  EXPECT_EQ(CompensatorError(path),
            path + ":4: unknown key feedback.kv_nm_s_rd (did you mean kv_nm_s_rad?)");
  const std::string far = Write("d.yaml", "type: pd\nfeedback:\n  lambda_per_s: 5.0\n  gain: 40\n");
  EXPECT_EQ(CompensatorError(far), far + ":3: missing required key feedback.kv_nm_s_rad");
}

TEST_F(Config, RejectsKeyThatDoesNotApplyToTheType) {
  // A pd compensator has no network: a leftover section is an error, not ignored.
  const std::string path = Write("c.yaml",
                                 "type: pd\nfeedback:\n  lambda_per_s: 5.0\n  kv_nm_s_rad: 40.0\n"
                                 "network: {}\n");
  EXPECT_EQ(CompensatorError(path), path + ":5: unknown key network");
}

TEST_F(Config, RejectsDuplicateTopLevelKey) {
  const std::string path = Write("j.yaml", std::string(kJoint) + "inertia_kg_m2: 0.03\n");
  EXPECT_EQ(JointError(path), path + ":11: duplicate key inertia_kg_m2");
}

TEST_F(Config, RejectsDuplicateNestedKey) {
  const std::string path = Write(
      "j.yaml", Replace(kJoint, "  coulomb_nm: 0.85\n", "  coulomb_nm: 0.85\n  coulomb_nm: 0.9\n"));
  EXPECT_EQ(JointError(path), path + ":9: duplicate key friction.coulomb_nm");
}

TEST_F(Config, RejectsMissingRequiredTopLevelKey) {
  const std::string path = Write("j.yaml", Replace(kJoint, "torque_limit_nm: 10.0\n", ""));
  EXPECT_EQ(JointError(path), path + ":1: missing required key torque_limit_nm");
}

TEST_F(Config, RejectsMissingRequiredNestedKey) {
  const std::string path = Write("j.yaml", Replace(kJoint, "  coulomb_nm: 0.85\n", ""));
  // The line is the first line of the `friction` map.
  EXPECT_EQ(JointError(path), path + ":4: missing required key friction.coulomb_nm");
}

TEST_F(Config, RejectsKeyWithoutValueAsMissing) {
  const std::string path =
      Write("j.yaml", Replace(kJoint, "inertia_kg_m2: 0.02", "inertia_kg_m2:"));
  EXPECT_EQ(JointError(path), path + ":1: missing required key inertia_kg_m2");
}

TEST_F(Config, AppliesDocumentedDefaultsForOptionalKeys) {
  // kJoint leaves out viscous, stiffness, gravity, substeps and the encoder.
  const JointParams joint = LoadJointFile(Write("j.yaml", kJoint));
  EXPECT_EQ(joint.viscous_nm_s_rad, 0.0);
  EXPECT_EQ(joint.stiffness_nm_rad, 0.0);
  EXPECT_EQ(joint.gravity_nm, 0.0);
  EXPECT_EQ(joint.integration_substeps, 10);
  EXPECT_EQ(joint.encoder.counts_per_rev, 0);
  EXPECT_EQ(joint.encoder.noise_std_rad, 0.0);
}

// ---- types ----------------------------------------------------------------

TEST_F(Config, RejectsStringForNumber) {
  const std::string path =
      Write("j.yaml", Replace(kJoint, "inertia_kg_m2: 0.02", "inertia_kg_m2: heavy"));
  EXPECT_EQ(JointError(path), path + ":1: inertia_kg_m2 = 'heavy' must be a number");
}

TEST_F(Config, RejectsListForNumber) {
  const std::string path =
      Write("j.yaml", Replace(kJoint, "  sigma0_nm_rad: 2000.0", "  sigma0_nm_rad: [2000.0]"));
  EXPECT_EQ(JointError(path), path + ":5: friction.sigma0_nm_rad = a list must be a number");
}

TEST_F(Config, RejectsMapForNumber) {
  const std::string path =
      Write("j.yaml", Replace(kJoint, "inertia_kg_m2: 0.02", "inertia_kg_m2: {value: 0.02}"));
  EXPECT_EQ(JointError(path), path + ":1: inertia_kg_m2 = a map must be a number");
}

TEST_F(Config, RejectsQuotedNumber) {
  const std::string path =
      Write("j.yaml", Replace(kJoint, "  static_nm: 1.2", "  static_nm: \"1.5\""));
  EXPECT_EQ(JointError(path),
            path + ":9: friction.static_nm = '1.5' must be a number, not a quoted string");
}

TEST_F(Config, RejectsBooleanForNumber) {
  const std::string path =
      Write("j.yaml", Replace(kJoint, "torque_limit_nm: 10.0", "torque_limit_nm: true"));
  EXPECT_EQ(JointError(path), path + ":2: torque_limit_nm = 'true' must be a number");
}

TEST_F(Config, RejectsFractionForInteger) {
  const std::string path = Write("j.yaml", std::string(kJoint) + "integration_substeps: 2.5\n");
  EXPECT_EQ(JointError(path), path + ":11: integration_substeps = '2.5' must be an integer");
}

TEST_F(Config, RejectsNumberForBoolean) {
  const std::string path = Write("c.yaml", std::string(kSrwnn) + "  projection: 1.0\n");
  EXPECT_EQ(CompensatorError(path),
            path + ":14: adaptation.projection = '1.0' must be true or false");
}

TEST_F(Config, RejectsScalarForSection) {
  const std::string path = Write("j.yaml",
                                 "inertia_kg_m2: 0.02\ntorque_limit_nm: 10.0\n"
                                 "friction: lugre\n");
  const std::string message = JointError(path);
  EXPECT_THAT(message, StartsWith(path + ":"));
  EXPECT_THAT(message, HasSubstr("friction must be a map of keys, found 'lugre'"));
}

TEST_F(Config, RejectsListAsTheWholeFile) {
  const std::string path = Write("j.yaml", "- inertia_kg_m2: 0.02\n");
  EXPECT_EQ(JointError(path), path + ":1: the file must be a map of keys, found a list");
}

// ---- values ---------------------------------------------------------------

TEST_F(Config, RejectsNan) {
  const std::string path =
      Write("j.yaml", Replace(kJoint, "  sigma0_nm_rad: 2000.0", "  sigma0_nm_rad: .nan"));
  EXPECT_EQ(JointError(path), path + ":5: friction.sigma0_nm_rad = nan must be finite");
}

TEST_F(Config, RejectsInfinity) {
  const std::string path =
      Write("j.yaml", Replace(kJoint, "inertia_kg_m2: 0.02", "inertia_kg_m2: .inf"));
  EXPECT_EQ(JointError(path), path + ":1: inertia_kg_m2 = inf must be finite");
}

TEST_F(Config, RejectsNegativeInfinityWhereOnlyFinitenessIsRequired) {
  const std::string path = Write("s.yaml", Replace(ScenarioYaml(), "  period_s: 6.0\n",
                                                   "  period_s: 6.0\n  offset_rad: -.inf\n"));
  EXPECT_EQ(ScenarioError(path), path + ":9: trajectory.offset_rad = -inf must be finite");
}

TEST_F(Config, RejectsNegativeInertia) {
  const std::string path =
      Write("j.yaml", Replace(kJoint, "inertia_kg_m2: 0.02", "inertia_kg_m2: -0.02"));
  EXPECT_EQ(JointError(path), path + ":1: inertia_kg_m2 = -0.02 must be > 0");
}

TEST_F(Config, RejectsStaticBelowCoulombFriction) {
  const std::string path = Write("j.yaml", Replace(kJoint, "  static_nm: 1.2", "  static_nm: 0.5"));
  EXPECT_EQ(JointError(path),
            path + ":9: friction.static_nm = 0.5 must be >= friction.coulomb_nm = 0.85");
}

TEST_F(Config, RejectsZeroServoPeriod) {
  const std::string path =
      Write("s.yaml", Replace(ScenarioYaml(), "servo_period_s: 0.001", "servo_period_s: 0"));
  EXPECT_EQ(ScenarioError(path), path + ":2: servo_period_s = 0 must be > 0");
}

TEST_F(Config, RejectsSteadyStateStartAtEndOfRun) {
  const std::string path = Write("s.yaml", Replace(ScenarioYaml(), "duration_s: 7.0\n",
                                                   "duration_s: 7.0\nsteady_state_from_s: 7.0\n"));
  EXPECT_EQ(ScenarioError(path), path + ":4: steady_state_from_s = 7 must be < duration_s = 7");
}

TEST_F(Config, RejectsDefaultSteadyStateStartAfterEndOfRun) {
  // Left out, the window starts after one trajectory period (6 s) — past a 5 s run.
  const std::string path =
      Write("s.yaml", Replace(ScenarioYaml(), "duration_s: 7.0", "duration_s: 5.0"));
  const std::string message = ScenarioError(path);
  EXPECT_THAT(message, StartsWith(path + ":"));
  EXPECT_THAT(message, HasSubstr("steady_state_from_s = 6 must be < duration_s = 5"));
}

TEST_F(Config, RejectsNegativeSeed) {
  const std::string path =
      Write("s.yaml", Replace(ScenarioYaml(), "duration_s: 7.0\n", "duration_s: 7.0\nseed: -3\n"));
  EXPECT_EQ(ScenarioError(path), path + ":4: seed = -3 must be >= 0");
}

TEST_F(Config, RejectsBadValueInInlineJoint) {
  const std::string joint_line = "joint: " + kConfigDir + "/joints/nominal.yaml\n";
  std::string inline_joint = "joint:\n";
  for (const char* line = kJoint; *line != '\0';) {
    const char* end = line;
    while (*end != '\n') ++end;
    inline_joint += "  " + std::string(line, end + 1);
    line = end + 1;
  }
  const std::string path =
      Write("s.yaml", Replace(ScenarioYaml(), joint_line,
                              Replace(inline_joint, "  static_nm: 1.2", "  static_nm: 0.5")));
  EXPECT_EQ(ScenarioError(path), path +
                                     ":13: joint.friction.static_nm = 0.5 must be >= "
                                     "joint.friction.coulomb_nm = 0.85");
}

// ---- enums ----------------------------------------------------------------

TEST_F(Config, RejectsUnknownFrictionModel) {
  const std::string path = Write("j.yaml", Replace(kJoint, "model: lugre", "model: dahl"));
  EXPECT_EQ(
      JointError(path),
      path + ":4: friction.model = 'dahl' must be one of: lugre, stribeck, coulomb-viscous, gms");
}

TEST_F(Config, RejectsUnknownTrajectoryType) {
  const std::string path = Write("s.yaml", Replace(ScenarioYaml(), "type: sine", "type: square"));
  EXPECT_EQ(ScenarioError(path),
            path +
                ":6: trajectory.type = 'square' must be one of: sine, smooth-step, ramp, "
                "multi-sine, velocity-sweep");
}

TEST_F(Config, RejectsUnknownCompensatorType) {
  const std::string path = Write("c.yaml", Replace(kSrwnn, "type: srwnn", "type: pid"));
  EXPECT_EQ(CompensatorError(path),
            path + ":1: type = 'pid' must be one of: " + CompensatorNames());
  EXPECT_EQ(CompensatorNames(), "pd, pd-coulomb, model, srwnn, torque-profile");
}

TEST_F(Config, RejectsUnknownCompensatorTypeInInlineLane) {
  const std::string path =
      Write("s.yaml",
            Replace(ScenarioYaml(), "    compensator: " + kConfigDir + "/compensators/pd.yaml\n",
                    "    compensator:\n      type: pid\n"
                    "      feedback: {lambda_per_s: 5.0, kv_nm_s_rad: 40.0}\n"));
  EXPECT_EQ(ScenarioError(path),
            path + ":12: lanes[0].compensator.type = 'pid' must be one of: " + CompensatorNames());
}

TEST_F(Config, RejectsUnknownNetworkInput) {
  const std::string path =
      Write("c.yaml", Replace(kSrwnn, "inputs: [e, e_dot]", "inputs: [e, e_ddot]"));
  EXPECT_EQ(CompensatorError(path),
            path +
                ":6: network.inputs[1] = 'e_ddot' must be one of: e, e_dot, r, theta_d, "
                "theta_d_dot, theta_d_ddot");
}

// ---- lanes ----------------------------------------------------------------

TEST_F(Config, RejectsEmptyLaneList) {
  const std::string yaml = ScenarioYaml();
  const std::string path = Write("s.yaml", yaml.substr(0, yaml.find("lanes:")) + "lanes: []\n");
  EXPECT_EQ(ScenarioError(path), path + ":9: lanes must list at least one lane");
}

TEST_F(Config, RejectsLanesThatAreNotAList) {
  const std::string yaml = ScenarioYaml();
  const std::string path = Write("s.yaml", yaml.substr(0, yaml.find("lanes:")) + "lanes: pd\n");
  EXPECT_EQ(ScenarioError(path), path + ":9: lanes must be a list of lanes");
}

TEST_F(Config, RejectsDuplicateLaneNames) {
  const std::string lane =
      "  - name: pd\n    compensator: " + kConfigDir + "/compensators/pd.yaml\n";
  const std::string path = Write("s.yaml", ScenarioYaml() + lane);
  EXPECT_EQ(ScenarioError(path), path + ":12: lanes[1].name = pd must be unique among lanes");
}

TEST_F(Config, RejectsEmptyLaneName) {
  const std::string path =
      Write("s.yaml", Replace(ScenarioYaml(), "  - name: pd", "  - name: \"\""));
  EXPECT_EQ(ScenarioError(path), path + ":10: lanes[0].name must not be empty");
}

// ---- SRWNN array sizes ----------------------------------------------------

TEST_F(Config, RejectsInputScaleOfWrongSize) {
  const std::string path =
      Write("c.yaml", Replace(kSrwnn, "input_scale: [0.005, 0.05]", "input_scale: [0.005]"));
  EXPECT_EQ(CompensatorError(path),
            path + ":7: network.input_scale has 1 values, must have 2 (one per input)");
}

TEST_F(Config, RejectsTranslationOfWrongSize) {
  const std::string path = Write("c.yaml", Replace(kSrwnn, "translation: [[0.0, 0.0], [0.0, 0.0]]",
                                                   "translation: [[0.0, 0.0], [0.0]]"));
  EXPECT_EQ(CompensatorError(path),
            path +
                ":9: network.translation has 3 values, must have 4 (inputs × product_nodes = 2 "
                "× 2)");
}

TEST_F(Config, RejectsDilationSizedForOtherProductNodeCount) {
  const std::string path = Write("c.yaml", Replace(kSrwnn, "product_nodes: 2", "product_nodes: 3"));
  EXPECT_EQ(CompensatorError(path),
            path +
                ":9: network.translation has 4 values, must have 6 (inputs × product_nodes = 2 "
                "× 3)");
}

TEST_F(Config, RejectsFlatListForPerNodeArray) {
  const std::string path = Write(
      "c.yaml", Replace(kSrwnn, "dilation: [[5.0, 5.0], [5.0, 5.0]]", "dilation: [5.0, 5.0]"));
  EXPECT_EQ(CompensatorError(path),
            path + ":10: network.dilation[0] = '5.0' must be a list (one value per product node)");
}

TEST_F(Config, RejectsZeroDilation) {
  const std::string path = Write("c.yaml", Replace(kSrwnn, "dilation: [[5.0, 5.0], [5.0, 5.0]]",
                                                   "dilation: [[5.0, 5.0], [5.0, 0.0]]"));
  EXPECT_EQ(CompensatorError(path), path + ":10: network.dilation[1][1] = 0 must be > 0");
}

// ---- SRWNN input scaling ----------------------------------------------------

// kSrwnn with self-scaling inputs: lines 7–9 are the scaling keys.
std::string RunningPeakSrwnn() {
  return Replace(kSrwnn, "  input_scale: [0.005, 0.05]\n",
                 "  input_scaling: running-peak\n"          // 7
                 "  input_scale_floor: [1.0e-6, 1.0e-4]\n"  // 8
                 "  input_scale_memory_s: 20.0\n");         // 9
}

TEST_F(Config, ReadsRunningPeakInputScaling) {
  const CompensatorParams p = LoadCompensatorFile(Write("c.yaml", RunningPeakSrwnn()));
  EXPECT_EQ(p.Get<SrwnnCompensator>().network.input_scaling, InputScaling::kRunningPeak);
  EXPECT_EQ(p.Get<SrwnnCompensator>().network.input_scale_floor, (std::vector<double>{1e-6, 1e-4}));
  EXPECT_DOUBLE_EQ(p.Get<SrwnnCompensator>().network.input_scale_memory_s, 20.0);
  EXPECT_TRUE(p.Get<SrwnnCompensator>().network.input_scale.empty());
  // Without the key the scaling is the fixed one (the files written before it).
  const CompensatorParams fixed = LoadCompensatorFile(Write("f.yaml", kSrwnn));
  EXPECT_EQ(fixed.Get<SrwnnCompensator>().network.input_scaling, InputScaling::kFixed);
  EXPECT_EQ(fixed.Get<SrwnnCompensator>().network.input_scale, (std::vector<double>{0.005, 0.05}));
}

TEST_F(Config, RejectsUnknownInputScaling) {
  const std::string path =
      Write("c.yaml", Replace(RunningPeakSrwnn(), "running-peak", "running-max"));
  EXPECT_EQ(CompensatorError(path), path +
                                        ":7: network.input_scaling = 'running-max' must be one "
                                        "of: fixed, running-peak");
}

TEST_F(Config, RejectsFixedScaleUnderRunningPeak) {
  const std::string path = Write(
      "c.yaml", Replace(RunningPeakSrwnn(), "  input_scale_memory_s: 20.0\n",
                        "  input_scale_memory_s: 20.0\n  input_scale: [0.005, 0.05]\n"));  // 10
  EXPECT_EQ(CompensatorError(path),
            path +
                ":10: network.input_scale is for network.input_scaling = fixed only (here "
                "it is running-peak)");
}

TEST_F(Config, RejectsRunningPeakKeysUnderFixedScale) {
  const std::string path = Write("c.yaml", Replace(kSrwnn, "  product_nodes: 2\n",
                                                   "  input_scale_memory_s: 20.0\n"  // 8
                                                   "  product_nodes: 2\n"));
  EXPECT_EQ(CompensatorError(path),
            path +
                ":8: network.input_scale_memory_s is for network.input_scaling = "
                "running-peak only (here it is fixed)");
}

TEST_F(Config, RejectsRunningPeakWithoutItsKeys) {
  const std::string no_memory =
      Write("m.yaml", Replace(RunningPeakSrwnn(), "  input_scale_memory_s: 20.0\n", ""));
  EXPECT_EQ(CompensatorError(no_memory),
            no_memory + ":6: missing required key network.input_scale_memory_s");
  const std::string no_floor =
      Write("f.yaml", Replace(RunningPeakSrwnn(), "  input_scale_floor: [1.0e-6, 1.0e-4]\n", ""));
  EXPECT_EQ(CompensatorError(no_floor),
            no_floor + ":6: missing required key network.input_scale_floor");
}

TEST_F(Config, RejectsBadInputScaleFloorAndMemory) {
  const std::string size =
      Write("s.yaml", Replace(RunningPeakSrwnn(), "[1.0e-6, 1.0e-4]", "[1.0e-6]"));
  EXPECT_EQ(CompensatorError(size),
            size + ":8: network.input_scale_floor has 1 values, must have 2 (one per input)");
  const std::string zero =
      Write("z.yaml", Replace(RunningPeakSrwnn(), "[1.0e-6, 1.0e-4]", "[1.0e-6, 0]"));
  EXPECT_EQ(CompensatorError(zero), zero + ":8: network.input_scale_floor[1] = 0 must be > 0");
  const std::string memory =
      Write("t.yaml",
            Replace(RunningPeakSrwnn(), "input_scale_memory_s: 20.0", "input_scale_memory_s: -1"));
  EXPECT_EQ(CompensatorError(memory), memory + ":9: network.input_scale_memory_s = -1 must be > 0");
  const std::string text = Write("q.yaml", Replace(RunningPeakSrwnn(), "input_scale_memory_s: 20.0",
                                                   "input_scale_memory_s: \"20\""));
  EXPECT_EQ(CompensatorError(text), text +
                                        ":9: network.input_scale_memory_s = '20' must be a "
                                        "number, not a quoted string");
}

// ---- files ----------------------------------------------------------------

TEST_F(Config, RejectsMissingFileNamingThePath) {
  const std::string path = (dir_ / "no_such_joint.yaml").string();
  EXPECT_EQ(JointError(path), "cannot open config file '" + path + "': No such file or directory");
}

TEST_F(Config, RejectsDirectoryNamingThePath) {
  const std::string path = (dir_ / "joints.yaml").string();
  fs::create_directories(path);
  EXPECT_THAT(JointError(path), HasSubstr(path));
}

TEST_F(Config, RejectsEmptyFile) {
  const std::string path = Write("j.yaml", "# nothing but a comment\n");
  EXPECT_EQ(JointError(path), path + ": the file is empty");
}

TEST_F(Config, ReportsYamlSyntaxErrorWithLine) {
  const std::string path =
      Write("j.yaml", "inertia_kg_m2: 0.02\ntorque_limit_nm: 10.0\n  friction: 3\n");
  EXPECT_EQ(JointError(path), path + ":3:11: YAML syntax error: illegal map value");
}

TEST_F(Config, ReportsUnclosedFlowMapWithLine) {
  const std::string path =
      Write("j.yaml", "inertia_kg_m2: 0.02\nfriction: {model: lugre\ntorque_limit_nm: 10.0\n");
  const std::string message = JointError(path);
  EXPECT_THAT(message, StartsWith(path + ":3:"));
  EXPECT_THAT(message, HasSubstr("YAML syntax error"));
}

TEST_F(Config, ReportsBadJointFileReferencedFromScenario) {
  EXPECT_EQ(ScenarioError(kDataDir + "/scenario_with_bad_joint.yaml"),
            kDataDir + "/scenario_with_bad_joint.yaml:5: joint: " + kDataDir +
                "/joint_static_below_coulomb.yaml:10: friction.static_nm = 0.5 must be >= "
                "friction.coulomb_nm = 0.85");
}

TEST_F(Config, ReportsBadCompensatorFileReferencedFromScenario) {
  EXPECT_EQ(ScenarioError(kDataDir + "/scenario_with_bad_compensator.yaml"),
            kDataDir + "/scenario_with_bad_compensator.yaml:14: lanes[1].compensator: " + kDataDir +
                "/compensator_unknown_network_input.yaml:7: network.inputs[1] = 'e_ddot' must "
                "be one of: e, e_dot, r, theta_d, theta_d_dot, theta_d_ddot");
}

TEST_F(Config, ReportsMissingCompensatorFileReferencedFromScenario) {
  EXPECT_EQ(ScenarioError(kDataDir + "/scenario_with_missing_compensator.yaml"),
            kDataDir + "/scenario_with_missing_compensator.yaml:12: lanes[0].compensator: " +
                "cannot open config file '" + kDataDir +
                "/no_such_compensator.yaml': No such file or directory");
}

// ---- the shipped config files ----------------------------------------------

void ExpectNominalJoint(const JointParams& joint) {
  EXPECT_DOUBLE_EQ(joint.inertia_kg_m2, 0.02);
  EXPECT_EQ(joint.friction.model, FrictionModelType::kLuGre);
  EXPECT_DOUBLE_EQ(joint.friction.sigma0_nm_rad, 2000.0);
  EXPECT_DOUBLE_EQ(joint.friction.sigma1_nm_s_rad, 2.0);
  EXPECT_DOUBLE_EQ(joint.friction.sigma2_nm_s_rad, 0.3);
  EXPECT_DOUBLE_EQ(joint.friction.coulomb_nm, 0.85);
  EXPECT_DOUBLE_EQ(joint.friction.static_nm, 1.2);
  EXPECT_DOUBLE_EQ(joint.friction.stribeck_velocity_rad_s, 0.01);
  EXPECT_EQ(joint.encoder.counts_per_rev, 0);
  EXPECT_EQ(joint.encoder.noise_std_rad, 0.0);
}

void ExpectPaperFeedback(const FeedbackParams& feedback) {
  EXPECT_DOUBLE_EQ(feedback.lambda_per_s, 5.0);
  EXPECT_DOUBLE_EQ(feedback.kv_nm_s_rad, 40.0);
}

TEST_F(Config, ShippedNominalJointIsTheDocumentedJoint) {
  ExpectNominalJoint(LoadJointFile(kConfigDir + "/joints/nominal.yaml"));
}

TEST_F(Config, ShippedCompensatorsLoad) {
  const CompensatorParams pd = LoadCompensatorFile(kConfigDir + "/compensators/pd.yaml");
  EXPECT_EQ(pd.type, "pd");
  ExpectPaperFeedback(pd.Get<PdCompensator>());

  // SRWNN files appear as they are written; each must load with the paper's gains.
  for (const char* name : {"srwnn.yaml", "srwnn_paper.yaml", "srwnn_tuned.yaml"}) {
    const std::string path = kConfigDir + "/compensators/" + name;
    if (!fs::exists(path)) continue;
    SCOPED_TRACE(path);
    const CompensatorParams srwnn = LoadCompensatorFile(path);
    EXPECT_EQ(srwnn.type, "srwnn");
    ExpectPaperFeedback(srwnn.Get<SrwnnCompensator>().feedback);
    EXPECT_EQ(srwnn.Get<SrwnnCompensator>().network.product_nodes, 2);
    EXPECT_EQ(srwnn.Get<SrwnnCompensator>().adaptation.initial_weight, 0.0);
  }
  const std::string paper = kConfigDir + "/compensators/srwnn_paper.yaml";
  if (fs::exists(paper)) {
    const CompensatorParams srwnn = LoadCompensatorFile(paper);
    EXPECT_DOUBLE_EQ(srwnn.Get<SrwnnCompensator>().adaptation.learning_rate, 1300.0);
    EXPECT_EQ(srwnn.Get<SrwnnCompensator>().network.inputs,
              (std::vector<NetworkInput>{
                  NetworkInput::kError, NetworkInput::kErrorRate, NetworkInput::kDesiredPosition,
                  NetworkInput::kDesiredVelocity, NetworkInput::kDesiredAcceleration}));
  }
}

TEST_F(Config, ShippedPaperScenarioIsThePaperExperiment) {
  const ScenarioParams s = LoadScenarioFile(kConfigDir + "/scenarios/paper.yaml");
  EXPECT_EQ(s.name, "paper");
  EXPECT_DOUBLE_EQ(s.servo_period_s, 0.001);
  EXPECT_DOUBLE_EQ(s.duration_s, 30.0);
  EXPECT_DOUBLE_EQ(s.SteadyStateFrom(), 6.0);
  EXPECT_EQ(s.trajectory.type, TrajectoryType::kSine);
  EXPECT_DOUBLE_EQ(s.trajectory.amplitude_rad, 0.05);
  EXPECT_DOUBLE_EQ(s.trajectory.period_s, 6.0);
  EXPECT_DOUBLE_EQ(s.trajectory.offset_rad, 0.0);
  ExpectNominalJoint(s.joint);
  ASSERT_FALSE(s.lanes.empty());
  EXPECT_EQ(s.lanes[0].name, "pd");
  EXPECT_EQ(s.lanes[0].compensator.type, "pd");
  ExpectPaperFeedback(s.lanes[0].compensator.Get<PdCompensator>());
}

TEST_F(Config, EveryShippedScenarioLoads) {
  for (const char* name : {"paper.yaml", "srwnn_paper.yaml"}) {
    const std::string path = kConfigDir + "/scenarios/" + name;
    if (!fs::exists(path)) continue;
    SCOPED_TRACE(path);
    EXPECT_NO_THROW(LoadScenarioFile(path));
  }
}

// ---- loader defects found by these tests, fixed --------------------------------

TEST_F(Config, DirectoryIsReportedAsUnreadableNotEmpty) {
  const std::string path = (dir_ / "joints.yaml").string();
  fs::create_directories(path);
  EXPECT_THAT(JointError(path), HasSubstr("cannot read config file '" + path + "'"));
}

TEST_F(Config, RejectsNanSteadyStateStart) {
  const std::string path = Write("s.yaml", Replace(ScenarioYaml(), "duration_s: 7.0\n",
                                                   "duration_s: 7.0\nsteady_state_from_s: .nan\n"));
  EXPECT_EQ(ScenarioError(path), path + ":4: steady_state_from_s = nan must be finite");
}

TEST_F(Config, ScalarForSectionNamesItsLine) {
  const std::string path = Write("j.yaml",
                                 "inertia_kg_m2: 0.02\ntorque_limit_nm: 10.0\n"
                                 "friction: lugre\n");
  EXPECT_EQ(JointError(path), path + ":3: friction must be a map of keys, found 'lugre'");
}

TEST_F(Config, RejectsExplicitStringTagForNumber) {
  const std::string path =
      Write("j.yaml", Replace(kJoint, "inertia_kg_m2: 0.02", "inertia_kg_m2: !!str 0.02"));
  EXPECT_THAT(JointError(path), StartsWith(path + ":1: inertia_kg_m2 = '0.02' must be a number"));
}

TEST_F(Config, RejectsLaneNameThatIsNotAFileName) {
  const std::string path =
      Write("s.yaml", Replace(ScenarioYaml(), "  - name: pd", "  - name: ../pd"));
  EXPECT_THAT(ScenarioError(path), StartsWith(path + ":10: lanes[0].name = ../pd must be"));
}

TEST_F(Config, ReferencedFileErrorNamesTheScenarioToo) {
  const std::string scenario = kDataDir + "/scenario_with_missing_compensator.yaml";
  EXPECT_THAT(ScenarioError(scenario), HasSubstr(scenario + ":12: lanes[0].compensator"));
}

// ---- identification experiments -------------------------------------------

TEST_F(Config, ShippedIdentificationScenariosLoad) {
  const std::string dir = kConfigDir + "/scenarios/identification/";
  const ScenarioParams sweep = LoadScenarioFile(dir + "velocity_sweep.yaml");
  EXPECT_EQ(sweep.trajectory.type, TrajectoryType::kVelocitySweep);
  EXPECT_EQ(sweep.trajectory.sweep.Speeds().size(), 50u);
  EXPECT_GE(sweep.duration_s, sweep.trajectory.EndTime());
  EXPECT_LT(sweep.duration_s, sweep.trajectory.EndTime() + sweep.servo_period_s);
  const ScenarioParams presliding = LoadScenarioFile(dir + "presliding.yaml");
  ASSERT_EQ(presliding.lanes.size(), 1u);
  EXPECT_EQ(presliding.lanes[0].compensator.type, "torque-profile");
  EXPECT_DOUBLE_EQ(presliding.lanes[0].compensator.Get<TorqueProfileCompensator>().peak_torque_nm,
                   0.6);
  EXPECT_NEAR(presliding.duration_s,
              presliding.lanes[0].compensator.Get<TorqueProfileCompensator>().Duration(), 1e-12);
  const ScenarioParams trajectory = LoadScenarioFile(dir + "trajectory.yaml");
  EXPECT_EQ(trajectory.lanes[0].compensator.type, "pd");
}

TEST_F(Config, RejectsSweepScenarioShorterThanTheSweep) {
  const std::string source =
      RebasedScenarioYaml(kConfigDir + "/scenarios/identification/velocity_sweep.yaml", "", 1);
  const std::string path =
      Write("sweep.yaml", Replace(source, "duration_s: 193.07", "duration_s: 100"));
  EXPECT_THAT(ScenarioError(path),
              HasSubstr("duration_s = 100 must be >= the velocity sweep's duration 193.06"));
}

// Validated as written, never clamped first: 5000 is reported as 5000 (it was
// once clamped to 1000 and reported as that), a value beyond int as itself.
TEST_F(Config, RejectsSpeedsPerDecadeOutOfRangeWithTheValueInTheFile) {
  const std::string source =
      RebasedScenarioYaml(kConfigDir + "/scenarios/identification/velocity_sweep.yaml", "", 1);
  for (const std::string value : {"5000", "0", "-3", "10000000000"}) {
    SCOPED_TRACE(value);
    const std::string path =
        Write("sweep.yaml", Replace(source, "speeds_per_decade: 6", "speeds_per_decade: " + value));
    const std::string error = ScenarioError(path);
    EXPECT_THAT(error, StartsWith(path + ":"));
    EXPECT_THAT(error,
                HasSubstr(": trajectory.speeds_per_decade = " + value + " must be in [1, 100]"));
  }
}

TEST_F(Config, RejectsTorqueProfileCutShort) {
  const std::string source =
      RebasedScenarioYaml(kConfigDir + "/scenarios/identification/presliding.yaml", "", 1);
  const std::string path = Write("p.yaml", Replace(source, "duration_s: 6.6", "duration_s: 3"));
  EXPECT_THAT(ScenarioError(path),
              HasSubstr("duration_s = 3 must be >= lanes[0]'s torque profile duration 6.6 s"));
}

TEST_F(Config, TorqueProfileNeedsItsSectionNotFeedback) {
  const std::string path = Write("c.yaml", "type: torque-profile\nfeedback:\n  kv_nm_s_rad: 1\n");
  EXPECT_THAT(CompensatorError(path), HasSubstr("missing required key torque_profile"));
}

// A rebased scenario loads from anywhere and is the same experiment.
TEST_F(Config, RebasedScenarioLoadsFromAnotherDirectoryUnchanged) {
  const std::string source = kConfigDir + "/scenarios/identification/presliding.yaml";
  const std::string path = Write("elsewhere.yaml", RebasedScenarioYaml(source, "", 7));
  const ScenarioParams a = LoadScenarioFile(source);
  const ScenarioParams b = LoadScenarioFile(path);
  EXPECT_EQ(b.seed, 7u);
  EXPECT_EQ(b.duration_s, a.duration_s);
  EXPECT_EQ(b.joint.friction.sigma0_nm_rad, a.joint.friction.sigma0_nm_rad);
  EXPECT_EQ(b.lanes[0].compensator.Get<TorqueProfileCompensator>().step_hold_s,
            a.lanes[0].compensator.Get<TorqueProfileCompensator>().step_hold_s);
  const std::string joint =
      Write("other_joint.yaml", Replace(kJoint, "sigma0_nm_rad: 2000.0", "sigma0_nm_rad: 1500.0"));
  const ScenarioParams c =
      LoadScenarioFile(Write("elsewhere2.yaml", RebasedScenarioYaml(source, joint, 1)));
  EXPECT_EQ(c.joint.friction.sigma0_nm_rad, 1500.0);
}

// ---- fitted friction files: `fit:` in the fit directory, `friction_file:` beside ----------

constexpr const char* kFitted =
    "friction:\n  model: coulomb-viscous\n  coulomb_nm: 0.7\n  sigma2_nm_s_rad: 0.3\n";

// A model compensator whose friction comes from `source` (line 7).
std::string ModelYaml(const std::string& source) {
  return "type: model\n"          // 1
         "feedback:\n"            // 2
         "  lambda_per_s: 5.0\n"  // 3
         "  kv_nm_s_rad: 40.0\n"  // 4
         "inertia_kg_m2: 0.02\n"  // 5
         "observer: static\n" +   // 6
         source +
         "\n";  // 7
}

// ---- a lane's own joint and trajectory (multi-joint robots, issue 15) -------

// kJoint indented under a lane's `joint:` key (6 spaces).
std::string LaneInlineJoint(const std::string& joint) {
  std::string out = "    joint:\n";
  for (std::size_t at = 0; at < joint.size();) {
    const std::size_t end = joint.find('\n', at);
    out += "      " + joint.substr(at, end + 1 - at);
    at = end + 1;
  }
  return out;
}

TEST_F(Config, LaneWithoutJointOrTrajectoryGetsTheScenarios) {
  const ScenarioParams s = LoadScenarioFile(Write("s.yaml", ScenarioYaml()));
  ASSERT_EQ(s.lanes.size(), 1u);
  const LaneSpec& lane = s.lanes[0];
  EXPECT_FALSE(lane.own_joint);
  EXPECT_FALSE(lane.own_trajectory);
  EXPECT_TRUE(lane.joint_file.empty());
  EXPECT_DOUBLE_EQ(lane.joint.inertia_kg_m2, 0.02);
  EXPECT_DOUBLE_EQ(lane.joint.friction.static_nm, 1.2);
  EXPECT_DOUBLE_EQ(lane.joint.torque_limit_nm, 10.0);
  EXPECT_EQ(lane.trajectory.type, TrajectoryType::kSine);
  EXPECT_DOUBLE_EQ(lane.trajectory.amplitude_rad, 0.05);
  EXPECT_DOUBLE_EQ(lane.trajectory.period_s, 6.0);
  EXPECT_DOUBLE_EQ(lane.trajectory.phase_rad, 0.0);
}

TEST_F(Config, LaneReadsItsOwnJointFromAFileOrInline) {
  const std::string joint_file =
      Write("big.yaml", Replace(kJoint, "inertia_kg_m2: 0.02", "inertia_kg_m2: 0.5"));
  const std::string inline_joint =
      LaneInlineJoint(Replace(kJoint, "torque_limit_nm: 10.0", "torque_limit_nm: 3.0"));
  const std::string path = Write(
      "s.yaml", ScenarioYaml() +
                    "  - name: from-file\n"
                    "    joint: big.yaml\n"  // relative to the scenario file
                    "    compensator: " +
                    kConfigDir + "/compensators/pd.yaml\n" + "  - name: inline\n" + inline_joint +
                    "    compensator: " + kConfigDir + "/compensators/pd.yaml\n");
  const ScenarioParams s = LoadScenarioFile(path);
  ASSERT_EQ(s.lanes.size(), 3u);
  EXPECT_FALSE(s.lanes[0].own_joint);
  EXPECT_DOUBLE_EQ(s.lanes[0].joint.inertia_kg_m2, 0.02);
  EXPECT_TRUE(s.lanes[1].own_joint);
  EXPECT_EQ(fs::path(s.lanes[1].joint_file).lexically_normal(),
            fs::path(joint_file).lexically_normal());
  EXPECT_DOUBLE_EQ(s.lanes[1].joint.inertia_kg_m2, 0.5);
  EXPECT_DOUBLE_EQ(s.lanes[1].joint.torque_limit_nm, 10.0);
  EXPECT_TRUE(s.lanes[2].own_joint);
  EXPECT_TRUE(s.lanes[2].joint_file.empty());
  EXPECT_DOUBLE_EQ(s.lanes[2].joint.inertia_kg_m2, 0.02);
  EXPECT_DOUBLE_EQ(s.lanes[2].joint.torque_limit_nm, 3.0);
  // The scenario's own joint is untouched by the lanes'.
  EXPECT_DOUBLE_EQ(s.joint.inertia_kg_m2, 0.02);
  EXPECT_DOUBLE_EQ(s.joint.torque_limit_nm, 10.0);
}

TEST_F(Config, LaneTrajectoryIsAFullMapOrAPartialOverrideOfTheScenarios) {
  const std::string pd = "    compensator: " + kConfigDir + "/compensators/pd.yaml\n";
  const std::string path =
      Write("s.yaml", ScenarioYaml() + "  - name: phase\n" +
                          "    trajectory: {phase_rad: 1.5, amplitude_rad: 0.02}\n" + pd +
                          "  - name: ramp\n" +
                          "    trajectory: {type: ramp, velocity_rad_s: 0.01}\n" + pd);
  const ScenarioParams s = LoadScenarioFile(path);
  ASSERT_EQ(s.lanes.size(), 3u);
  EXPECT_FALSE(s.lanes[0].own_trajectory);
  const TrajectoryParams& phase = s.lanes[1].trajectory;
  EXPECT_TRUE(s.lanes[1].own_trajectory);
  EXPECT_EQ(phase.type, TrajectoryType::kSine);
  EXPECT_DOUBLE_EQ(phase.phase_rad, 1.5);
  EXPECT_DOUBLE_EQ(phase.amplitude_rad, 0.02);
  EXPECT_DOUBLE_EQ(phase.period_s, 6.0);  // the scenario's
  const TrajectoryParams& ramp = s.lanes[2].trajectory;
  EXPECT_EQ(ramp.type, TrajectoryType::kRamp);
  EXPECT_DOUBLE_EQ(ramp.velocity_rad_s, 0.01);
  EXPECT_DOUBLE_EQ(ramp.offset_rad, 0.0);  // a full map starts from the defaults
  EXPECT_DOUBLE_EQ(s.trajectory.phase_rad, 0.0);
}

TEST_F(Config, RejectsPartialTrajectoryKeyOfAnotherType) {
  const std::string path =
      Write("s.yaml", Replace(ScenarioYaml(), "  - name: pd\n",
                              "  - name: pd\n    trajectory: {height_rad: 0.1}\n"));
  EXPECT_EQ(ScenarioError(path), path + ":11: unknown key lanes[0].trajectory.height_rad");
}

TEST_F(Config, RejectsUnknownKeyInLanesInlineJoint) {
  const std::string path = Write(
      "s.yaml", Replace(ScenarioYaml(), "  - name: pd\n",
                        "  - name: pd\n" + LaneInlineJoint(Replace(kJoint, "  static_nm: 1.2\n",
                                                                   "  static_nm: 1.2\n"
                                                                   "  breakaway_nm: 1.3\n"))));
  // Line 11 `joint:`, kJoint from line 12: static_nm (its line 9) is 20.
  EXPECT_EQ(ScenarioError(path), path + ":21: unknown key lanes[0].joint.friction.breakaway_nm");
}

TEST_F(Config, RejectsUnknownKeyInLanesJointFileWithThatFilesLine) {
  const std::string joint = Write("j.yaml", std::string(kJoint) + "inertia_kgm2: 0.02\n");
  const std::string path = Write(
      "s.yaml", Replace(ScenarioYaml(), "  - name: pd\n", "  - name: pd\n    joint: j.yaml\n"));
  EXPECT_EQ(ScenarioError(path), path + ":11: lanes[0].joint: " + dir_.string() +
                                     "/j.yaml:11: unknown key inertia_kgm2");
}

TEST_F(Config, BadValueInLanesJointNamesTheLanesField) {
  const std::string scenario =
      ScenarioYaml() + "  - name: second\n" +
      LaneInlineJoint(Replace(kJoint, "inertia_kg_m2: 0.02", "inertia_kg_m2: -0.02")) +
      "    compensator: " + kConfigDir + "/compensators/pd.yaml\n";
  const std::string path = Write("s.yaml", scenario);
  // Line 12 `- name: second`, 13 `joint:`, 14 inertia.
  EXPECT_EQ(ScenarioError(path), path + ":14: lanes[1].joint.inertia_kg_m2 = -0.02 must be > 0");
}

TEST_F(Config, BadValueInLanesTrajectoryNamesTheLanesField) {
  const std::string path =
      Write("s.yaml", Replace(ScenarioYaml(), "  - name: pd\n",
                              "  - name: pd\n    trajectory: {period_s: -6.0}\n"));
  EXPECT_EQ(ScenarioError(path), path + ":11: lanes[0].trajectory.period_s = -6 must be > 0");
}

TEST_F(Config, DefaultSteadyStateStartsAfterTheSlowestLanesPeriod) {
  const std::string path =
      Write("s.yaml", Replace(Replace(ScenarioYaml(), "duration_s: 7.0", "duration_s: 12.0"),
                              "  - name: pd\n", "  - name: pd\n    trajectory: {period_s: 8.0}\n"));
  const ScenarioParams s = LoadScenarioFile(path);
  EXPECT_DOUBLE_EQ(s.SteadyStateFrom(), 8.0);
}

TEST_F(Config, RebasedScenarioKeepsLanesJointFile) {
  Write("big.yaml", Replace(kJoint, "inertia_kg_m2: 0.02", "inertia_kg_m2: 0.5"));
  const std::string source = Write(
      "s.yaml", Replace(ScenarioYaml(), "  - name: pd\n", "  - name: pd\n    joint: big.yaml\n"));
  fs::create_directories(dir_ / "elsewhere");
  const std::string rebased = (dir_ / "elsewhere" / "s.yaml").string();
  std::ofstream(rebased) << RebasedScenarioYaml(source, "", 7);
  const ScenarioParams s = LoadScenarioFile(rebased);
  EXPECT_DOUBLE_EQ(s.lanes[0].joint.inertia_kg_m2, 0.5);
}

// The distinct joints of a scenario's lanes (by their parameters).
std::size_t DistinctJoints(const ScenarioParams& s) {
  std::set<std::vector<double>> joints;
  for (const LaneSpec& lane : s.lanes) {
    const JointParams& j = lane.joint;
    const FrictionParams& f = j.friction;
    joints.insert({j.inertia_kg_m2, j.torque_limit_nm, f.sigma0_nm_rad, f.sigma1_nm_s_rad,
                   f.sigma2_nm_s_rad, f.coulomb_nm, f.static_nm, f.stribeck_velocity_rad_s});
  }
  return joints.size();
}

TEST_F(Config, ShippedArmHasSixDistinctJointsWithPdAndSrwnnOnEach) {
  ConfigOptions no_fits;
  no_fits.fit_dir = (dir_ / "no-fits").string();  // the model lanes' fits are not there
  std::vector<LeftOutLane> left_out;
  const ScenarioParams s = LoadScenarioFile(kConfigDir + "/scenarios/arm.yaml", no_fits, &left_out);
  EXPECT_EQ(s.lanes.size(), 12u);
  ASSERT_EQ(left_out.size(), 6u);
  EXPECT_EQ(left_out[0].lane, "j1-model");
  EXPECT_EQ(DistinctJoints(s), 6u);
  std::set<double> phases;
  for (const LaneSpec& lane : s.lanes) {
    EXPECT_TRUE(lane.own_joint) << lane.name;
    phases.insert(lane.trajectory.phase_rad);
    // θd(0) = 0: every joint starts where its trajectory does.
    EXPECT_NEAR(Trajectory(lane.trajectory).At(0.0).position_rad, 0.0, 1e-6) << lane.name;
  }
  EXPECT_EQ(phases.size(), 6u);
}

TEST_F(Config, ShippedCell16HasSixteenDistinctJoints) {
  const ScenarioParams s = LoadScenarioFile(kConfigDir + "/scenarios/cell16.yaml");
  EXPECT_EQ(s.lanes.size(), 16u);
  EXPECT_EQ(DistinctJoints(s), 16u);
}

class FitDir : public Config {
 protected:
  // dir_/fits/fitted.yaml, and the options that name dir_/fits.
  ConfigOptions Fits() const {
    fs::create_directories(dir_ / "fits");
    std::ofstream((dir_ / "fits" / "fitted.yaml").string()) << kFitted;
    ConfigOptions options;
    options.fit_dir = (dir_ / "fits").string();
    return options;
  }
  // The MissingFitError message of loading `path`, or a failure.
  static std::string MissingFit(const std::string& path, const ConfigOptions& options) {
    try {
      LoadCompensatorFile(path, options);
    } catch (const MissingFitError& e) {
      return e.what();
    }
    ADD_FAILURE() << path << " loaded without a MissingFitError";
    return "";
  }
};

TEST_F(FitDir, FitNameIsLookedUpInTheFitDirectory) {
  const ConfigOptions options = Fits();
  const CompensatorParams p =
      LoadCompensatorFile(Write("model.yaml", ModelYaml("fit: fitted.yaml")), options);
  EXPECT_DOUBLE_EQ(p.Get<ModelCompensator>().friction.coulomb_nm, 0.7);
  EXPECT_EQ(p.Get<ModelCompensator>().friction_file, options.fit_dir + "/fitted.yaml");
}

TEST_F(FitDir, FrictionFileStaysRelativeToTheFileThatNamesIt) {
  std::ofstream((dir_ / "beside.yaml").string()) << kFitted;
  ConfigOptions elsewhere;
  elsewhere.fit_dir = "/nonexistent";
  const CompensatorParams p =
      LoadCompensatorFile(Write("model.yaml", ModelYaml("friction_file: beside.yaml")), elsewhere);
  EXPECT_DOUBLE_EQ(p.Get<ModelCompensator>().friction.coulomb_nm, 0.7);
}

TEST_F(FitDir, MissingFitNamesFileLineKeyAndWhereItWasLookedFor) {
  ConfigOptions options;
  options.fit_dir = (dir_ / "no_fits").string();
  const std::string path = Write("model.yaml", ModelYaml("fit: fitted_lugre.yaml"));
  EXPECT_EQ(MissingFit(path, options),
            path + ":7: fit = 'fitted_lugre.yaml': the fitted friction " + "file " +
                options.fit_dir + "/fitted_lugre.yaml does not exist yet (fit directory " +
                options.fit_dir + ")");
  const std::string beside = Write("beside.yaml", ModelYaml("friction_file: gone.yaml"));
  EXPECT_THAT(MissingFit(beside, options),
              HasSubstr(beside + ":7: friction_file = 'gone.yaml': the fitted friction file " +
                        dir_.string() + "/gone.yaml does not exist yet (relative to " + beside));
}

TEST_F(FitDir, ExactlyOneFrictionSource) {
  const std::string both =
      Write("both.yaml", ModelYaml("fit: fitted.yaml\nfriction_file: fitted.yaml"));
  EXPECT_EQ(CompensatorError(both),
            both + ":8: fit, friction_file or friction: give only one of them");
  const std::string none = Write("none.yaml", ModelYaml(""));
  EXPECT_EQ(CompensatorError(none),
            none + ":5: fit, friction_file or friction: one of them is " + "required");
}

TEST_F(FitDir, ScenarioLeavesOutLanesWithoutTheirFitOnlyWhenAsked) {
  ConfigOptions options;
  options.fit_dir = (dir_ / "no_fits").string();
  const std::string model = Write("model.yaml", ModelYaml("fit: fitted.yaml"));
  const std::string scenario =
      Write("s.yaml", ScenarioYaml() + "  - name: model\n    compensator: " + model + "\n");
  try {
    LoadScenarioFile(scenario, options);
    ADD_FAILURE() << "loaded without the fit";
  } catch (const MissingFitError& e) {
    EXPECT_THAT(e.what(), StartsWith(scenario + ":13: lanes[1].compensator: " + model + ":7: fit"));
    EXPECT_EQ(e.fit_file(), options.fit_dir + "/fitted.yaml");
  }
  std::vector<LeftOutLane> left_out;
  const ScenarioParams s = LoadScenarioFile(scenario, options, &left_out);
  ASSERT_EQ(s.lanes.size(), 1u);
  EXPECT_EQ(s.lanes[0].name, "pd");
  ASSERT_EQ(left_out.size(), 1u);
  EXPECT_EQ(left_out[0].lane, "model");
  EXPECT_EQ(left_out[0].error.fit_file(), options.fit_dir + "/fitted.yaml");
  EXPECT_EQ(LoadScenarioFile(scenario, Fits(), &left_out).lanes.size(), 2u);

  // With no lane left, the first lane's missing fit is the error.
  const std::string only_model = Write(
      "m.yaml", Replace(ScenarioYaml(),
                        "  - name: pd\n    compensator: " + kConfigDir + "/compensators/pd.yaml\n",
                        "  - name: model\n    compensator: " + model + "\n"));
  left_out.clear();
  EXPECT_THROW(LoadScenarioFile(only_model, options, &left_out), MissingFitError);
}

TEST_F(FitDir, FitDirectoryIsTheGivenOneElseTheEnvironmentElseTheDefault) {
  const char* saved = std::getenv(kFitDirEnvironmentVariable);
  const std::string restore = saved ? saved : "";
  ::unsetenv(kFitDirEnvironmentVariable);
  EXPECT_EQ(FitDirectory(), "out/identification");
  EXPECT_EQ(ConfigOptions{}.fit_dir, "out/identification");
  ::setenv(kFitDirEnvironmentVariable, "", 1);
  EXPECT_EQ(FitDirectory(), "out/identification");
  ::setenv(kFitDirEnvironmentVariable, "/from/env", 1);
  EXPECT_EQ(FitDirectory(), "/from/env");
  EXPECT_EQ(ConfigOptions{}.fit_dir, "/from/env");
  EXPECT_EQ(FitDirectory("/given"), "/given");
  if (saved != nullptr) {
    ::setenv(kFitDirEnvironmentVariable, restore.c_str(), 1);
  } else {
    ::unsetenv(kFitDirEnvironmentVariable);
  }
}

// An inline compensator's friction_file is relative to the scenario: the
// rebased copy names it absolutely; a fit: name stays a name.
TEST_F(FitDir, RebasedScenarioKeepsInlineFitReferencesWorking) {
  const ConfigOptions options = Fits();
  std::ofstream((dir_ / "beside.yaml").string()) << kFitted;
  const std::string inline_model =
      "    compensator:\n      type: model\n      feedback: {lambda_per_s: 5.0, kv_nm_s_rad: "
      "40.0}\n      inertia_kg_m2: 0.02\n      observer: static\n";
  const std::string source =
      Write("s.yaml", ScenarioYaml() + "  - name: beside\n" + inline_model +
                          "      friction_file: beside.yaml\n  - name: fitted\n" + inline_model +
                          "      fit: fitted.yaml\n");
  fs::create_directories(dir_ / "elsewhere");
  const std::string rebased = (dir_ / "elsewhere" / "s.yaml").string();
  std::ofstream(rebased) << RebasedScenarioYaml(source, "", 1, options);
  const ScenarioParams s = LoadScenarioFile(rebased, options);
  ASSERT_EQ(s.lanes.size(), 3u);
  EXPECT_EQ(s.lanes[1].compensator.Get<ModelCompensator>().friction_file,
            (dir_ / "beside.yaml").string());
  EXPECT_EQ(s.lanes[2].compensator.Get<ModelCompensator>().friction_file,
            options.fit_dir + "/fitted.yaml");
}

// One table for the SRWNN input names, both ways.
TEST(NetworkInputNames, EveryNameReadsBackAsItsInput) {
  for (const NetworkInputNameEntry& entry : kNetworkInputNames) {
    EXPECT_STREQ(NetworkInputName(entry.input), entry.name);
  }
  EXPECT_EQ(kNetworkInputNames.size(), 6u);
}

}  // namespace
}  // namespace stiction::config
