#include "stiction/core/number_text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace stiction::core {
namespace {

TEST(NumberText, SignificantIsPrintfG) {
  EXPECT_EQ(Significant(0.85, 4), "0.85");
  EXPECT_EQ(Significant(1.2e-5, 4), "1.2e-05");
  EXPECT_EQ(Significant(2.0 / 3.0, 3), "0.667");
  EXPECT_EQ(Significant(123456.0, 4), "1.235e+05");
  EXPECT_EQ(Significant(0.1, 17), "0.10000000000000001");
  EXPECT_EQ(Significant(-0.0, 6), "-0");
}

TEST(NumberText, ScientificAndFixedArePrintfEAndF) {
  EXPECT_EQ(Scientific(4.8e-3, 3), "4.800e-03");
  EXPECT_EQ(Scientific(-12.5, 1), "-1.2e+01");
  EXPECT_EQ(Fixed(4.8e-3, 4), "0.0048");
  EXPECT_EQ(Fixed(2.5, 0), "2");
}

TEST(NumberText, NonFiniteValuesReadAsPrintfWritesThem) {
  EXPECT_EQ(Significant(std::numeric_limits<double>::infinity(), 4), "inf");
  EXPECT_EQ(Scientific(-std::numeric_limits<double>::infinity(), 3), "-inf");
  EXPECT_EQ(Fixed(std::nan(""), 2), "nan");
}

TEST(NumberText, LongTextIsNotCut) {
  // 1e300 in fixed form: 301 digits, the point and two decimals.
  const std::string text = Fixed(1e300, 2);
  EXPECT_EQ(text.size(), 304u);
  EXPECT_EQ(text.substr(0, 2), "10");
  EXPECT_EQ(text.substr(text.size() - 3), ".00");
}

}  // namespace
}  // namespace stiction::core
