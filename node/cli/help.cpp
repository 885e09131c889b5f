#include "node/cli/help.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <vector>

namespace disnode::node {

namespace {

// the width of the left column (the option and its value's name), and of the whole text
constexpr std::size_t kOptionColumn = 30;
constexpr std::size_t kTextWidth = 100;

// the words of a text in lines of at most `width` characters (a longer word alone on its line)
std::vector<std::string> wrapped(const std::string& text, std::size_t width) {
  std::vector<std::string> lines;
  std::istringstream words(text);
  std::string line;
  for (std::string word; words >> word;) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty() || lines.empty()) lines.push_back(line);
  return lines;
}

// each line of a text wrapped at kTextWidth; lines that start with a space (examples) kept as
// they are
std::string wrapped_text(const std::string& text) {
  std::istringstream lines(text);
  std::string out;
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line[0] == ' ') {
      out += line + "\n";
      continue;
    }
    for (const std::string& part : wrapped(line, kTextWidth)) out += part + "\n";
  }
  return out;
}

// the edits (insert, delete, replace a character) that turn a into b (Levenshtein)
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t k = 0; k <= b.size(); ++k) row[k] = k;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t k = 1; k <= b.size(); ++k) {
      const std::size_t above = row[k];
      row[k] = std::min({row[k] + 1, row[k - 1] + 1, diagonal + (a[i - 1] == b[k - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string upper(std::string text) {
  for (char& c : text)
    c = c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

}  // namespace

HelpFormatter::HelpFormatter() {
  column_width(kOptionColumn);
  label("Positionals", "Arguments");
}

std::string HelpFormatter::make_option(const CLI::Option* option, bool is_positional) const {
  const std::string left =
      "  " + make_option_name(option, is_positional) + make_option_opts(option);
  const std::vector<std::string> lines =
      wrapped(make_option_desc(option), kTextWidth - kOptionColumn - 2);
  std::string out = left;
  const std::string indent(kOptionColumn + 2, ' ');
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (i == 0 && left.size() + 1 < indent.size()) {
      out += std::string(indent.size() - left.size(), ' ') + lines[i] + "\n";
    } else {
      out += (i == 0 ? "\n" : "") + indent + lines[i] + "\n";
    }
  }
  return out;
}

std::string HelpFormatter::make_description(const CLI::App* app) const {
  return wrapped_text(app->get_description()) + "\n";
}

std::string HelpFormatter::make_footer(const CLI::App* app) const {
  return wrapped_text(app->get_footer());
}

std::string HelpFormatter::make_option_name(const CLI::Option* option, bool is_positional) const {
  if (is_positional) return upper(option->get_name(true, false));
  return option->get_name(false, true);
}

std::string HelpFormatter::make_option_opts(const CLI::Option* option) const {
  if (option->get_positional() || option->get_expected_max() == 0) return {};
  const std::string value = option->get_option_text();
  std::string text = " " + (value.empty() ? upper(option->get_single_name()) : value);
  if (option->get_expected_max() > 1) text += " ...";
  return text;
}

std::string HelpFormatter::make_option_desc(const CLI::Option* option) const {
  std::string text = option->get_description();
  if (option->get_required() && !option->get_positional()) text += " (required)";
  if (!option->get_default_str().empty()) text += " (default " + option->get_default_str() + ")";
  return text;
}

std::string HelpFormatter::make_usage(const CLI::App* app, std::string name) const {
  if (app->get_parent() != nullptr) return CLI::Formatter::make_usage(app, std::move(name));
  return "Usage: " + name + " COMMAND [OPTIONS]   (disnode help COMMAND: its options)\n";
}

void describe(CLI::App* command, const std::string& synopsis, const std::string& details,
              const std::vector<std::string>& examples) {
  command->description(synopsis);
  command->group("Commands");
  std::string footer = details.empty() ? "" : details + "\n\n";
  footer += "Examples:";
  for (const std::string& example : examples) footer += "\n  " + example;
  command->footer(footer);
}

std::optional<std::string> nearest_option(const CLI::App& command, const std::string& word) {
  std::optional<std::string> best;
  std::size_t best_distance = 0;
  for (const CLI::Option* option : command.get_options()) {
    for (const std::string& name : option->get_lnames()) {
      const std::string candidate = "--" + name;
      const std::size_t d = edit_distance(word, candidate);
      if (!best || d < best_distance) {
        best = candidate;
        best_distance = d;
      }
    }
  }
  const std::size_t bare = word.size() > 2 ? word.size() - 2 : 0;  // without the dashes
  if (best && best_distance <= 2 && 2 * best_distance < bare) return best;

  // else the one option the word begins ("--flight-path" of "--flight-path-deg")
  std::optional<std::string> begun;
  for (const CLI::Option* option : command.get_options()) {
    for (const std::string& name : option->get_lnames()) {
      if (bare < 3 || ("--" + name).rfind(word, 0) != 0) continue;
      if (begun) return std::nullopt;
      begun = "--" + name;
    }
  }
  return begun;
}

}  // namespace disnode::node
