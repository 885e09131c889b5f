#include "dynamics/format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace disnode {
namespace {

// the same figure by iostreams, an independent formatter
std::string stream_fixed(double value, int digits) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << value;
  return out.str();
}

TEST(FormatNumber, FixedDigitsAgreeWithIostreams) {
  for (const double x : {0.0, -0.0, 1.0, -2.5, 3.14159265, 1234.5678, -0.004999, 1e6 / 3.0}) {
    for (int digits = 0; digits <= 4; ++digits) {
      const std::string pattern = "%." + std::to_string(digits) + "f";
      EXPECT_EQ(format_number(pattern.c_str(), x), stream_fixed(x, digits)) << pattern << " " << x;
    }
  }
}

TEST(FormatNumber, TextAroundTheNumberAndOtherConversions) {
  EXPECT_EQ(format_number("%.2f deg", 3.14159), "3.14 deg");
  EXPECT_EQ(format_number("G %.1f", 1.04), "G 1.0");
  EXPECT_EQ(format_number("%.1e", 12345.0), "1.2e+04");
  EXPECT_EQ(format_number("%.4g", 0.000123456), "0.0001235");
  EXPECT_EQ(format_number(" %+.4gi", 2.0), " +2i");
  EXPECT_EQ(format_number("%.0f", std::numeric_limits<double>::infinity()), "inf");
}

TEST(FormatNumber, CutAtSixtyThreeCharacters) {
  const std::string text = format_number("%.0f", 1e80);
  EXPECT_EQ(text.size(), 63u);
  EXPECT_EQ(text.substr(0, 2), "10");
}

}  // namespace
}  // namespace disnode
