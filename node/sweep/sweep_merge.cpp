#include "node/sweep/sweep_merge.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <system_error>

#include "config/text.hpp"
#include "dynamics/error.hpp"
#include "node/io/usage_error.hpp"
#include "node/sweep/sweep_files.hpp"
#include "node/sweep/sweep_live.hpp"

namespace disnode::node {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

[[noreturn]] void refuse(const fs::path& file, const std::string& what) {
  throw UsageError("--merge: " + file.string() + ": " + what);
}

// a regular file of at most max_bytes (a FIFO or a device refused at once)
config::InputFile open_part_file(const fs::path& path, std::uintmax_t max_bytes) {
  try {
    return config::open_input_file(path, max_bytes);
  } catch (const config::ParseError& e) {
    refuse(path, e.message());
  }
}

// one part: its directory, its sweep.json, and the configurations it holds
struct Part {
  fs::path dir;
  Json manifest;
  std::size_t first = 0, end = 0;
};

// the keys of sweep.json, each with its type; every part's must equal the first part's but for
// first and end
struct ManifestKey {
  const char* name;
  bool (*valid)(const Json&);
  const char* expected;
};
constexpr ManifestKey kManifestKeys[] = {
    {"scenario", [](const Json& v) { return v.is_string(); }, "a string"},
    {"name", [](const Json& v) { return v.is_string(); }, "a string"},
    {"scenario_hash", [](const Json& v) { return v.is_string(); }, "a string"},
    {"duration_s", [](const Json& v) { return v.is_number(); }, "a number"},
    {"rate_hz", [](const Json& v) { return v.is_number(); }, "a number"},
    {"seed", [](const Json& v) { return v.is_number_unsigned(); }, "an integer >= 0"},
    {"heartbeat_stagger", [](const Json& v) { return v.is_boolean(); }, "true or false"},
    {"aircraft", [](const Json& v) { return v.is_number_unsigned() && v > 0; }, "an integer >= 1"},
    {"listeners", [](const Json& v) { return v.is_number_unsigned() && v > 0; }, "an integer >= 1"},
    {"crowd", [](const Json& v) { return v.is_null() || v.is_object(); }, "an object or null"},
    {"configurations", [](const Json& v) { return v.is_number_unsigned(); }, "an integer >= 0"},
    {"axes", [](const Json& v) { return v.is_object(); }, "an object"},
    {"first", [](const Json& v) { return v.is_number_unsigned(); }, "an integer >= 0"},
    {"end", [](const Json& v) { return v.is_number_unsigned(); }, "an integer >= 0"},
    {"live_s", [](const Json& v) { return v.is_null() || v.is_number(); }, "a number or null"},
};

// DIR/sweep.json, read within its size limit and checked key by key
Part read_part(const fs::path& dir) {
  const fs::path path = dir / "sweep.json";
  const config::InputFile file = open_part_file(path, kMaxManifestBytes);
  std::string text;
  char buffer[1 << 14];
  for (std::size_t got; (got = std::fread(buffer, 1, sizeof buffer, file.get())) > 0;) {
    text.append(buffer, got);
    if (text.size() > kMaxManifestBytes) refuse(path, "expected at most 1 MB; it grew");
  }
  Part part{dir, {}, 0, 0};
  try {
    part.manifest = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    refuse(path, std::string("expected JSON: ") + e.what());
  }
  if (!part.manifest.is_object()) refuse(path, "expected a JSON object");
  for (const ManifestKey& key : kManifestKeys) {
    const auto found = part.manifest.find(key.name);
    if (found == part.manifest.end()) {
      refuse(path, std::string("\"") + key.name + "\": expected " + key.expected +
                       ", got nothing (the key is missing)");
    }
    if (!key.valid(*found)) {
      refuse(path, std::string("\"") + key.name + "\": expected " + key.expected + ", got " +
                       (found->is_number() ? found->dump() : std::string(found->type_name())));
    }
  }
  part.first = part.manifest["first"].get<std::size_t>();
  part.end = part.manifest["end"].get<std::size_t>();
  const auto grid = part.manifest["configurations"].get<std::size_t>();
  if (part.first > part.end || part.end > grid) {
    refuse(path, "expected first <= end <= configurations, got " + std::to_string(part.first) +
                     ", " + std::to_string(part.end) + " and " + std::to_string(grid));
  }
  return part;
}

// The fields of a CSV line, split at the commas outside double quotes.
std::vector<std::string_view> csv_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '"') quoted = !quoted;
    if (line[i] == ',' && !quoted) {
      fields.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  }
  fields.push_back(line.substr(start));
  return fields;
}

// A part's CSV file read line by line within the limits: a regular file, lines of at most
// kMaxCsvLineBytes, each ended by a newline.
class PartCsv {
 public:
  explicit PartCsv(fs::path path)
      : path_(std::move(path)), file_(open_part_file(path_, kMaxPartCsvBytes)) {}

  // The next line without its newline, or false at the end of the file.
  bool next(std::string& line) {
    char buffer[kMaxCsvLineBytes + 2];
    if (std::fgets(buffer, sizeof buffer, file_.get()) == nullptr) {
      if (std::ferror(file_.get()) != 0) fail("cannot read the file");
      return false;
    }
    ++number_;
    const std::size_t length = std::strlen(buffer);
    if (length == 0 || buffer[length - 1] != '\n') {
      fail(length > kMaxCsvLineBytes ? "expected lines of at most 4096 bytes"
                                     : "expected a line ended by a newline (the file is cut)");
    }
    line.assign(buffer, length - 1);
    return true;
  }

  // The header, which must be this one.
  void expect_header(std::string_view header) {
    std::string line;
    if (!next(line) || line != header) fail("expected the header " + std::string(header));
  }

  [[noreturn]] void fail(const std::string& what) const {
    refuse(number_ > 0 ? fs::path(path_.string() + ":" + std::to_string(number_)) : path_, what);
  }

 private:
  fs::path path_;
  config::InputFile file_;
  int number_ = 0;
};

// The rows of one file of one part, checked, appended to `out`.
class JoinedFile {
 public:
  JoinedFile(const fs::path& path, std::string_view header) : path_(path) {
    file_ = std::fopen(path.c_str(), "wb");
    if (file_ == nullptr) throw RunError(path.string() + ": cannot write: " + std::strerror(errno));
    add(header);
  }
  ~JoinedFile() {
    if (file_ != nullptr) std::fclose(file_);
  }
  JoinedFile(const JoinedFile&) = delete;
  JoinedFile& operator=(const JoinedFile&) = delete;

  void add(std::string_view line) {
    if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() ||
        std::fputc('\n', file_) == EOF) {
      throw RunError(path_.string() + ": write failed: " + std::strerror(errno));
    }
  }
  void close() {
    const int status = std::fclose(file_);
    file_ = nullptr;
    if (status != 0) throw RunError(path_.string() + ": write failed: " + std::strerror(errno));
  }

 private:
  fs::path path_;
  std::FILE* file_ = nullptr;
};

// the configuration number of a row, which must lie in [first, end) and not go back
std::size_t row_configuration(const PartCsv& csv, std::string_view field, const Part& part,
                              std::size_t previous) {
  const auto c = config::parse_integer(field);
  if (!c || *c < 0 || static_cast<std::size_t>(*c) < part.first ||
      static_cast<std::size_t>(*c) >= part.end || static_cast<std::size_t>(*c) < previous) {
    csv.fail("expected a configuration of this part, in order (" + std::to_string(part.first) +
             " to " + std::to_string(part.end) + " less 1), got '" + config::printable(field) +
             "'");
  }
  return static_cast<std::size_t>(*c);
}

// results.csv: for each configuration of the part, one row per aircraft and then its `all` row
void join_results(const Part& part, std::size_t aircraft, JoinedFile& out) {
  PartCsv csv(part.dir / "results.csv");
  csv.expect_header(kResultsHeader);
  const std::size_t columns = csv_fields(kResultsHeader).size();
  std::string line;
  for (std::size_t c = part.first; c < part.end; ++c) {
    for (std::size_t k = 0; k <= aircraft; ++k) {
      const bool all = k == aircraft;
      if (!csv.next(line)) {
        csv.fail("ends before configuration " + std::to_string(c) + "'s " +
                 (all ? "`all` row" : "row of aircraft " + std::to_string(k + 1)) + " (" +
                 std::to_string(aircraft + 1) + " rows a configuration)");
      }
      const std::vector<std::string_view> fields = csv_fields(line);
      if (fields.size() != columns) {
        csv.fail("expected " + std::to_string(columns) + " fields, got " +
                 std::to_string(fields.size()));
      }
      if (fields[0] != std::to_string(c) || (fields[kResultsEntityColumn] == "all") != all) {
        csv.fail("expected configuration " + std::to_string(c) + "'s " +
                 (all ? "`all` row" : "row of aircraft " + std::to_string(k + 1)) + ", got '" +
                 config::printable(line) + "'");
      }
      out.add(line);
    }
  }
  if (csv.next(line))
    csv.fail("expected nothing after configuration " + std::to_string(part.end - 1) + "'s rows");
}

// timeline.csv, receivers.csv, cells.csv and live.csv: rows of the part's configurations in
// order; receivers.csv one per configuration and receiving node, live.csv one per configuration
// and aircraft
void join_rows(const Part& part, const std::string& name, std::string_view header,
               std::size_t rows_per_configuration, JoinedFile& out) {
  PartCsv csv(part.dir / name);
  csv.expect_header(header);
  const std::size_t columns = csv_fields(header).size();
  std::size_t previous = part.first, rows = 0;
  for (std::string line; csv.next(line); ++rows) {
    const std::vector<std::string_view> fields = csv_fields(line);
    if (fields.size() != columns) {
      csv.fail("expected " + std::to_string(columns) + " fields, got " +
               std::to_string(fields.size()));
    }
    previous = row_configuration(csv, fields[0], part, previous);
    out.add(line);
  }
  if (rows_per_configuration > 0 && rows != rows_per_configuration * (part.end - part.first)) {
    csv.fail("expected " + std::to_string(rows_per_configuration * (part.end - part.first)) +
             " rows, got " + std::to_string(rows));
  }
}

// every file of the merge under its temporary name, then renamed
void write_merged(const std::vector<Part>& parts, const fs::path& out) {
  const Json& first = parts.front().manifest;
  const auto aircraft = first["aircraft"].get<std::size_t>();
  PartialFiles files(out);
  {
    JoinedFile results(files.path("results.csv"), kResultsHeader);
    for (const Part& p : parts) join_results(p, aircraft, results);
    results.close();
  }
  {
    JoinedFile timeline(files.path("timeline.csv"), kTimelineHeader);
    for (const Part& p : parts) join_rows(p, "timeline.csv", kTimelineHeader, 0, timeline);
    timeline.close();
  }
  {
    JoinedFile receivers(files.path("receivers.csv"), kReceiversHeader);
    const auto listeners = first["listeners"].get<std::size_t>();
    for (const Part& p : parts) {
      join_rows(p, "receivers.csv", kReceiversHeader, listeners, receivers);
    }
    receivers.close();
  }
  {
    JoinedFile cells(files.path("cells.csv"), kCellsHeader);
    for (const Part& p : parts) join_rows(p, "cells.csv", kCellsHeader, 0, cells);
    cells.close();
  }
  if (!first["live_s"].is_null()) {
    JoinedFile live(files.path("live.csv"), kLiveHeader);
    for (const Part& p : parts) join_rows(p, "live.csv", kLiveHeader, aircraft, live);
    live.close();
  }
  Json whole = first;
  whole["first"] = 0;
  whole["end"] = first["configurations"];
  write_text(files.path("sweep.json"), whole.dump(2) + "\n");
  files.commit();
}

}  // namespace

void merge_parts(const std::vector<fs::path>& dirs, const fs::path& out) {
  std::vector<Part> parts;
  for (const fs::path& dir : dirs) parts.push_back(read_part(dir));
  std::stable_sort(parts.begin(), parts.end(),
                   [](const Part& a, const Part& b) { return a.first < b.first; });

  // the parts must be one scenario's grid, each configuration once
  const Part& front = parts.front();
  std::size_t expected = 0;
  for (const Part& p : parts) {
    for (const ManifestKey& key : kManifestKeys) {
      const std::string_view name = key.name;
      if (name == "first" || name == "end") continue;
      if (p.manifest[key.name] != front.manifest[key.name]) {
        refuse(p.dir / "sweep.json", "of another sweep (its " + std::string(name) +
                                         " differs from " + (front.dir / "sweep.json").string() +
                                         "'s)");
      }
    }
    if (p.first != expected) {
      throw UsageError("--merge: configurations from " + std::to_string(expected) +
                       " are missing or twice (" + p.dir.string() + " starts at " +
                       std::to_string(p.first) + ")");
    }
    expected = p.end;
  }
  const auto grid = front.manifest["configurations"].get<std::size_t>();
  if (expected != grid) {
    throw UsageError("--merge: the parts hold configurations up to " + std::to_string(expected) +
                     " of " + std::to_string(grid));
  }

  // the files, checked as they are joined; a directory made here goes again on a failure
  std::error_code error;
  const bool existed = fs::exists(out, error);
  fs::create_directories(out, error);
  if (!fs::is_directory(out)) {
    throw UsageError("--out: cannot create directory " + out.string() +
                     (error ? ": " + error.message() : ""));
  }
  try {
    write_merged(parts, out);
  } catch (...) {
    if (!existed) fs::remove(out, error);
    throw;
  }
}

}  // namespace disnode::node
