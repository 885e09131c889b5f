#include "node/tools/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>

#include "config/text.hpp"
#include "dynamics/format.hpp"
#include "node/io/usage_error.hpp"

namespace disnode::node {

namespace {

namespace fs = std::filesystem;
using config::counted;

// site, application, entity
using EntityKey = std::tuple<std::uint64_t, std::uint64_t, std::uint64_t>;

// The values of one summary, each checked where it is read: `where` names the file and the
// place in it ("out/a/summary.json: remote[2]").
class Fields {
 public:
  Fields(const Json& object, std::string where) : object_(object), where_(std::move(where)) {
    if (!object_.is_object()) throw UsageError(where_ + ": expected a JSON object");
  }
  const Json& value(const char* key) const {
    const auto found = object_.find(key);
    if (found == object_.end()) throw UsageError(where_ + ": no key " + config::in_quotes(key));
    return *found;
  }
  double number(const char* key) const {
    const Json& v = value(key);
    if (!v.is_number()) throw UsageError(where_ + ": " + key + ": expected a number");
    return v.get<double>();
  }
  std::uint64_t count(const char* key) const {
    const Json& v = value(key);
    if (!v.is_number_unsigned()) throw UsageError(where_ + ": " + key + ": expected a count");
    return v.get<std::uint64_t>();
  }
  // a number, or nothing where summary.json wrote null (an error that overflowed)
  std::optional<double> number_or_null(const char* key) const {
    if (value(key).is_null()) return std::nullopt;
    return number(key);
  }
  std::string text(const char* key) const {
    const Json& v = value(key);
    if (!v.is_string()) throw UsageError(where_ + ": " + key + ": expected a string");
    return config::printable(v.get<std::string>());
  }
  // each element of the array under key, with its place
  std::vector<Fields> each(const char* key) const {
    const Json& v = value(key);
    if (!v.is_array()) throw UsageError(where_ + ": " + key + ": expected an array");
    std::vector<Fields> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      out.emplace_back(v[i], where_ + ": " + key + "[" + std::to_string(i) + "]");
    }
    return out;
  }
  Fields object(const char* key) const { return Fields(value(key), where_ + ": " + key); }
  const Json& json() const { return object_; }

 private:
  const Json& object_;
  std::string where_;
};

// rows of cells as left-aligned columns, indented
std::string table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> widths;
  for (const auto& row : rows) {
    widths.resize(std::max(widths.size(), row.size()));
    for (std::size_t i = 0; i < row.size(); ++i) widths[i] = std::max(widths[i], row[i].size());
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line = "  ";
    for (std::size_t i = 0; i < row.size(); ++i) {
      line += row[i] + std::string(i + 1 < row.size() ? widths[i] - row[i].size() + 2 : 0, ' ');
    }
    out += line + "\n";
  }
  return out;
}

// one local aircraft of one node
struct Aircraft {
  EntityKey key;
  std::string marking;  // its call sign, or "entity S:A:E"
  std::size_t owner;    // the node that flies it
  std::uint64_t pdus_sent = 0;
};

// what a viewer measured of one aircraft
struct Viewed {
  std::uint64_t samples = 0;
  std::optional<double> position_rms_m, position_max_m, orientation_rms_deg, orientation_max_deg;
};

}  // namespace

std::vector<NodeSummary> load_node_summaries(const std::vector<fs::path>& log_dirs) {
  std::vector<NodeSummary> nodes;
  for (const fs::path& dir : log_dirs) {
    const fs::path file = dir / "summary.json";
    Json summary = Json::parse(config::read_text_file(file), nullptr, false);
    if (summary.is_discarded()) throw UsageError(file.string() + ": not JSON");
    if (!summary.is_object()) throw UsageError(file.string() + ": expected a JSON object");
    fs::path name = dir;
    if (name.filename().empty()) name = name.parent_path();  // "out/demo/node_a/"
    nodes.push_back({.name = name.filename().string(), .summary = std::move(summary)});
  }
  return nodes;
}

Report make_report(const std::vector<NodeSummary>& nodes) {
  std::vector<Fields> summaries;
  for (const NodeSummary& n : nodes) summaries.emplace_back(n.summary, n.name + "/summary.json");

  // every aircraft, by owner, and every entity each node held
  std::vector<Aircraft> aircraft;
  std::vector<std::map<EntityKey, Viewed>> seen(nodes.size());
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const Fields& s = summaries[n];
    const std::uint64_t site = s.count("site"), application = s.count("application");
    for (const Fields& local : s.each("local")) {
      const EntityKey key{site, application, local.count("entity")};
      const std::string marking = local.text("marking");
      aircraft.push_back({.key = key,
                          .marking = marking.empty() ? "entity " + std::to_string(site) + ":" +
                                                           std::to_string(application) + ":" +
                                                           std::to_string(std::get<2>(key))
                                                     : marking,
                          .owner = n,
                          .pdus_sent = local.count("pdus_sent")});
    }
    for (const Fields& remote : s.each("remote")) {
      const Fields error = remote.object("dr_error");
      seen[n][{remote.count("site"), remote.count("application"), remote.count("entity")}] = {
          .samples = error.count("samples"),
          .position_rms_m = error.number_or_null("position_rms_m"),
          .position_max_m = error.number_or_null("position_max_m"),
          .orientation_rms_deg = error.number_or_null("orientation_rms_deg"),
          .orientation_max_deg = error.number_or_null("orientation_max_deg")};
    }
  }

  // who saw whom
  Report report;
  std::vector<std::string> missing;
  std::vector<std::vector<std::string>> rows{{"who saw whom"}};
  for (const Aircraft& a : aircraft) rows[0].push_back(a.marking);
  double duration_s = 0;
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    duration_s = std::max(duration_s, summaries[n].number("duration_s"));
    std::vector<std::string> row{nodes[n].name + " (site " +
                                 std::to_string(summaries[n].count("site")) + ")"};
    for (const Aircraft& a : aircraft) {
      if (a.owner == n) {
        row.push_back("own");
      } else if (seen[n].count(a.key) > 0) {
        row.push_back("seen");
      } else {
        row.push_back("-");
        missing.push_back(nodes[n].name + " never saw " + a.marking);
      }
    }
    rows.push_back(row);
  }
  report.text = "\ndisnode report: " + counted(nodes.size(), "node", "nodes") + ", " +
                counted(aircraft.size(), "aircraft", "aircraft") + ", " +
                format_number("%.0f", duration_s) + " s\n\n" + table(rows);

  // per aircraft: its owner's send rate, and the error its viewers measured
  rows = {{"aircraft", "owner", "PDUs/s", "position RMS", "max", "orientation RMS", "max",
           "PDUs measured"}};
  for (const Aircraft& a : aircraft) {
    const double owner_s = summaries[a.owner].number("duration_s");
    std::vector<std::string> row{
        a.marking, nodes[a.owner].name,
        format_number("%.2f", owner_s > 0 ? static_cast<double>(a.pdus_sent) / owner_s : 0.0)};
    std::uint64_t samples = 0;
    double position_ss = 0, orientation_ss = 0, position_max = 0, orientation_max = 0;
    bool overflowed = false;
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      const auto v = seen[n].find(a.key);
      if (n == a.owner || v == seen[n].end() || v->second.samples == 0) continue;
      const Viewed& w = v->second;
      if (!w.position_rms_m || !w.position_max_m || !w.orientation_rms_deg ||
          !w.orientation_max_deg) {
        overflowed = true;
        continue;
      }
      samples += w.samples;
      position_ss += *w.position_rms_m * *w.position_rms_m * static_cast<double>(w.samples);
      orientation_ss +=
          *w.orientation_rms_deg * *w.orientation_rms_deg * static_cast<double>(w.samples);
      position_max = std::max(position_max, *w.position_max_m);
      orientation_max = std::max(orientation_max, *w.orientation_max_deg);
    }
    if (samples == 0) {
      const std::string none = overflowed ? "overflow" : "-";
      row.insert(row.end(), {none, none, none, none, "0"});
    } else {
      const double n = static_cast<double>(samples);
      row.insert(row.end(), {format_number("%.3f m", std::sqrt(position_ss / n)),
                             format_number("%.3f m", position_max),
                             format_number("%.2f deg", std::sqrt(orientation_ss / n)),
                             format_number("%.2f deg", orientation_max), std::to_string(samples)});
    }
    rows.push_back(row);
  }
  report.text +=
      "\nPDUs/s: what each owner sent. Dead-reckoning error: where the viewers drew the\n"
      "aircraft, against the truth in its next PDU\n" +
      table(rows);

  // per node: did it keep up, and what did the network do
  rows = {{"node", "frames", "late", "skipped", "PDUs sent", "refused", "received", "malformed",
           "dropped", "why it sent"}};
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const Fields& s = summaries[n];
    std::vector<std::string> reasons;
    for (const auto& [reason, count] : s.object("send_reasons").json().items()) {
      if (!count.is_number_unsigned()) {
        throw UsageError(nodes[n].name + "/summary.json: send_reasons: " + reason +
                         ": expected a count");
      }
      if (count.get<std::uint64_t>() > 0) {
        reasons.push_back(config::printable(reason) + " " +
                          std::to_string(count.get<std::uint64_t>()));
      }
    }
    rows.push_back({nodes[n].name, std::to_string(s.count("frames")),
                    std::to_string(s.count("late_frames")),
                    std::to_string(s.count("frames_skipped")), std::to_string(s.count("pdus_sent")),
                    std::to_string(s.count("send_errors")),
                    std::to_string(s.count("pdus_received")), std::to_string(s.count("malformed")),
                    std::to_string(s.count("dropped")), config::join(reasons, ", ")});
  }
  report.text += "\n" + table(rows) + "\n";

  // the verdict
  report.everyone_seen = missing.empty();
  if (!missing.empty()) {
    report.text += "NOT every node saw every aircraft: " + config::join(missing, "; ") + "\n";
    return report;
  }
  std::set<EntityKey> others;
  for (const auto& held : seen) {
    for (const auto& [key, viewed] : held) {
      if (std::none_of(aircraft.begin(), aircraft.end(),
                       [&key](const Aircraft& a) { return a.key == key; }))
        others.insert(key);
    }
  }
  report.text += others.empty() ? "every node saw every other node's aircraft\n"
                                : "every node saw every other node's aircraft (and " +
                                      counted(others.size(), "entity", "entities") +
                                      " of other programs on the same group and port)\n";
  return report;
}

int report(const ReportOptions& options) {
  const Report r = make_report(load_node_summaries(options.log_dirs));
  std::printf("%s", r.text.c_str());
  return r.everyone_seen ? 0 : 1;
}

}  // namespace disnode::node
