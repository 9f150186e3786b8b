#include "stiction/cli/field_flags.h"

#include <gtest/gtest.h>

#include <string>

namespace stiction::cli {
namespace {

constexpr FieldFlag kFlags[] = {
    {"ros.rate_hz", "--ros-rate-hz"},
    {"mode", "--mode"},
    {"joint_names", "--ros-joint-names"},
};

TEST(InFlagNames, ReplacesWholeFieldNames) {
  EXPECT_EQ(InFlagNames("ros.rate_hz = 2000 must be <= 1000", kFlags),
            "--ros-rate-hz = 2000 must be <= 1000");
  EXPECT_EQ(InFlagNames("interface ros2 needs mode realtime.", kFlags),
            "interface ros2 needs --mode realtime.");
  EXPECT_EQ(InFlagNames("joint_names: joint a is named twice", kFlags),
            "--ros-joint-names: joint a is named twice");
}

TEST(InFlagNames, LeavesLongerNamesAndFlagsAlone) {
  // Part of another field, an identifier, or already a flag: not the field.
  EXPECT_EQ(InFlagNames("ros.joint_names: 2 name(s)", kFlags), "ros.joint_names: 2 name(s)");
  EXPECT_EQ(InFlagNames("ros.rate_hz_max and modes", kFlags), "ros.rate_hz_max and modes");
  EXPECT_EQ(InFlagNames("--mode realtime", kFlags), "--mode realtime");
  EXPECT_EQ(InFlagNames("the timing mode.lockstep", kFlags), "the timing mode.lockstep");
  EXPECT_EQ(InFlagNames("/tmp/mode/log.csv:2: bad (mode)", kFlags),
            "/tmp/mode/log.csv:2: bad (--mode)");
}

TEST(WithFlagNames, ReportsAValidationErrorOfAListedFieldInFlags) {
  try {
    WithFlagNames(kFlags, []() -> int {
      throw core::ValidationError("ros.rate_hz", "ros.rate_hz = -5 must be >= 0");
    });
    FAIL() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_STREQ(e.what(), "--ros-rate-hz = -5 must be >= 0");
  }
  EXPECT_EQ(WithFlagNames(kFlags, [] { return 7; }), 7);
}

TEST(WithFlagNames, PassesOtherErrorsOnAsTheyCame) {
  // A field no flag sets (a config file's, found by its loader) keeps its
  // type and key, and its words.
  try {
    WithFlagNames(kFlags, []() -> int {
      throw core::ValidationError("lugre.fs_nm", "lugre.fs_nm = 0.5 must be >= mode");
    });
    FAIL() << "no error";
  } catch (const core::ValidationError& e) {
    EXPECT_EQ(e.key(), "lugre.fs_nm");
    EXPECT_STREQ(e.what(), "lugre.fs_nm = 0.5 must be >= mode");
  }
  EXPECT_THROW(WithFlagNames(kFlags, []() -> int { throw core::ConfigError("mode"); }),
               core::ConfigError);
}

}  // namespace
}  // namespace stiction::cli
