#pragma once
// node/sweep_report.py, embedded at build time (node/sweep_report_script.cpp.in): `disnode
// sweep` pipes it to python3, so the program needs no path to its sources.

#include <string_view>

namespace disnode::node {

extern const std::string_view kSweepReportScript;

}  // namespace disnode::node
