#include "node/sweep/sweep_files.hpp"

#include <cstdio>
#include <fstream>
#include <system_error>

#include "dynamics/error.hpp"

namespace disnode::node {

std::string scenario_hash(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a 64: offset basis, then prime per byte
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

PartialFiles::~PartialFiles() {
  if (committed_) return;
  for (const std::string& name : names_) {
    std::error_code ignored;
    std::filesystem::remove(dir_ / (name + ".partial"), ignored);
  }
}

std::filesystem::path PartialFiles::path(const std::string& name) {
  names_.push_back(name);
  return dir_ / (name + ".partial");
}

void PartialFiles::commit() {
  for (const std::string& name : names_) {
    std::error_code error;
    std::filesystem::rename(dir_ / (name + ".partial"), dir_ / name, error);
    if (error) throw RunError("cannot write " + (dir_ / name).string() + ": " + error.message());
  }
  committed_ = true;
}

void write_text(const std::filesystem::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out.flush()) throw RunError("cannot write " + path.string());
}

}  // namespace disnode::node
