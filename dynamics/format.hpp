#pragma once
// Text of one number in a printf pattern, for the tables of the tools and the HUD's labels:
// format_number("%.2f deg", 3.14159) is "3.14 deg".

#include <string>

namespace disnode {

// What std::snprintf writes for one double under a printf pattern with one conversion of a
// double (%f, %e, %g and their flags), cut at 63 characters.
std::string format_number(const char* pattern, double value);

}  // namespace disnode
