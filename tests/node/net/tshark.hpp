#pragma once
// Wireshark's tshark as an independent decoder, for the tests that write PDUs to a pcap and
// read them back (tshark_test.cpp: Entity State; tshark_interaction_test.cpp: the interaction
// PDUs): the shell command, its output split into fields, and tshark 4.0's known ways.

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "node/net/pcap.hpp"
#include "pdu/header.hpp"

namespace disnode::node::tshark_testing {

// tshark prints an f32 with 6 significant digits and an f64 with 15
constexpr double kF32PrintRelTol = 5e-6;
constexpr double kF64PrintRelTol = 5e-15;
// tshark truncates the DIS timestamp to microseconds and divides by 2^31 - 1, not 2^31
constexpr double kTimestampTolS = 3e-6;

// where the PDUs of a test pcap come from and go to: DIS's port, the usual example group
inline const Ipv4Endpoint kSource{{127, 0, 0, 1}, 3000};
inline const Ipv4Endpoint kGroup{{239, 1, 2, 3}, 3000};

inline bool have_tshark() {
  return std::system("command -v tshark >/dev/null 2>&1") == 0;
}

// the exit status and stdout of a shell command
struct Output {
  int status = -1;
  std::string text;
};
inline Output run(const std::string& command) {
  Output out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char chunk[4096];
  for (std::size_t n; (n = std::fread(chunk, 1, sizeof chunk, pipe)) > 0;)
    out.text.append(chunk, n);
  out.status = ::pclose(pipe);
  return out;
}

inline std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

inline std::string hex(unsigned value, int digits) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%0*x", digits, value);
  return text;
}

// what tshark 4.0 shows of an articulated record's value: it reads every version's value as an
// f32 then a u32 of padding, so a v6 f64 appears split in its high and low halves
inline std::pair<float, std::uint32_t> tshark_value(pdu::ProtocolVersion version, double value) {
  if (version == pdu::ProtocolVersion::v7) return {static_cast<float>(value), 0u};
  const auto bits = std::bit_cast<std::uint64_t>(value);
  return {std::bit_cast<float>(static_cast<std::uint32_t>(bits >> 32)),
          static_cast<std::uint32_t>(bits & 0xFFFFFFFFu)};
}

// tshark on a file; fails the test if tshark itself fails (a bad filter, say)
inline std::string tshark(const std::filesystem::path& file, const std::string& arguments) {
  const Output out = run("tshark -r '" + file.string() + "' " + arguments + " 2>/dev/null");
  EXPECT_EQ(out.status, 0) << "tshark " << arguments;
  return out.text;
}

// the lines tshark prints for the fields asked, one per packet, each split at the tabs
inline std::vector<std::vector<std::string>> tshark_fields(const std::filesystem::path& file,
                                                           const std::vector<std::string>& fields) {
  std::string arguments = "-o ip.check_checksum:TRUE -T fields -E separator=/t -E occurrence=a";
  for (const std::string& field : fields) arguments += " -e " + field;
  std::string text = tshark(file, arguments);
  if (!text.empty() && text.back() == '\n') text.pop_back();
  std::vector<std::vector<std::string>> rows;
  for (const std::string& line : split(text, '\n')) rows.push_back(split(line, '\t'));
  return rows;
}

// what must find nothing in a clean capture
inline const std::string kProblems =
    "-Y '!dis || _ws.malformed || _ws.expert.severity >= warning' -T fields -e frame.number";

inline std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("disnode_tshark_test_" + std::to_string(::getpid()) + "_" + name);
}

}  // namespace disnode::node::tshark_testing
