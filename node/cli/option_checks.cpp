#include "node/cli/option_checks.hpp"

#include <climits>
#include <system_error>

#include "node/io/usage_error.hpp"
#include "node/tools/fly.hpp"

namespace disnode::node {

CLI::Validator number_in(const config::Range& range, const std::string& unit) {
  const std::string what = range.describe() + (unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [range, what](std::string& text) -> std::string {
        const auto value = config::parse_number(text);
        if (value && range.contains(*value)) return {};
        return "expected " + what + ", got " + config::in_quotes(text);
      },
      what);
}

CLI::Validator duration_check() {
  return number_in(kDurationRangeS, "s");
}

CLI::Validator file_argument() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::filesystem::path path = text;
        std::error_code error;
        if (std::filesystem::symlink_status(path, error).type() !=
            std::filesystem::file_type::not_found) {
          return CLI::ExistingFile(text);
        }
        // a word that looks like no file name is a stray argument, not a missing file
        if (path.has_extension() || text.find('/') != std::string::npos) {
          // the whole path (a path is at most PATH_MAX), made printable
          return "no such file: '" + config::printable(text, PATH_MAX) + "'";
        }
        return "stray argument " + config::in_quotes(text) +
               " (the arguments are files, and there is no such file; options start with --)";
      },
      "FILE");
}

void make_parent_folders(const std::filesystem::path& file, const std::string& option) {
  const std::filesystem::path parent = file.parent_path();
  if (parent.empty()) return;
  std::error_code error;
  std::filesystem::create_directories(parent, error);
  if (error) {
    throw UsageError(option + " " + file.string() + ": cannot create the folder " +
                     parent.string() + ": " + error.message());
  }
}

}  // namespace disnode::node
