// The command line as a user meets it (node/cli/): `disnode help [COMMAND]` and --version, each
// command's options with the defaults of the settings structs they fill, a misspelt option
// answered with the right one, a stray argument named as such, every file written under a
// folder that does not exist yet, the summary that ends a `run` without --log, `run --web` of an
// exercise with no piloted aircraft, and `disnode report` of hand-made log folders.

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "config/exercise.hpp"
#include "config/text.hpp"
#include "node/cli/run.hpp"
#include "node/live/snapshot.hpp"
#include "node/sweep/sweep.hpp"
#include "node/tools/fly.hpp"
#include "node/tools/inspect.hpp"
#include "node/tools/plot.hpp"
#include "node/tools/record.hpp"
#include "node/tools/replay.hpp"
#include "node/tools/report.hpp"
#include "node/tools/workbench.hpp"
#include "render/image.hpp"
#include "tests/node/command.hpp"
#include "tests/node/own_network.hpp"

namespace disnode::node {
namespace {

namespace fs = std::filesystem;
using disnode::testing::own_group;
using disnode::testing::own_port;
using disnode::testing::run_disnode;

using disnode::testing::kConfig;
const std::string kA4 = kConfig + "/aircraft/a4.dat";

// what the struct default reads as in help: the shortest text of the number
std::string text_of(double value) {
  return config::format_number(value);
}

// the lines of `help` that document an option ("  --duration S   Simulated time, s (default
// 60)" and the lines its description wraps onto), joined by spaces
std::string option_line(const std::string& help, const std::string& option) {
  std::istringstream lines(help);
  std::string entry;
  for (std::string line; std::getline(lines, line);) {
    const std::size_t start = line.find_first_not_of(' ');
    if (!entry.empty()) {
      if (start == std::string::npos || start <= 2) break;
      entry += " " + line.substr(start);
    } else if (start == 2 && line.compare(start, option.size(), option) == 0 &&
               (line.size() == start + option.size() || line[start + option.size()] == ' ')) {
      entry = line;
    }
  }
  return entry;
}

// an option whose default depends on another option, checked on its own
const std::string kTwoDefaults = "two";

// every option of every command, with the default its settings struct gives ("" for none)
std::map<std::string, std::vector<std::pair<std::string, std::string>>> expected_options() {
  const FlyOptions fly;
  const RunOptions run;
  const SnapshotOptions snapshot;
  const InspectOptions inspect;
  const RecordOptions record;
  const ReplayOptions replay;
  const ConditionOptions condition;
  const PlotOptions plot;
  const auto group = [](const TransportSettings& t) {
    return std::vector<std::pair<std::string, std::string>>{
        {"--group", t.group}, {"--port", std::to_string(t.port)}, {"--interface", t.interface}};
  };
  const std::vector<std::pair<std::string, std::string>> conditions{
      {"--type", ""},
      {"--airspeed", ""},
      {"--altitude", ""},
      {"--flight-path-deg", text_of(condition.flight_path_deg)}};
  const auto size = [](int w, int h) { return std::to_string(w) + "x" + std::to_string(h); };

  std::map<std::string, std::vector<std::pair<std::string, std::string>>> all;
  all["fly"] = {{"--duration", text_of(fly.duration_s)},
                {"--rate", text_of(fly.rate_hz)},
                {"--controls", ""},
                {"--orientation", "quaternion"},
                {"--renormalise", ""},
                {"--out", fly.out.string()},
                {"--pdus", ""},
                {"--dis-version", std::to_string(fly.dis_version)},
                {"--input", ""},
                {"--plot", ""},
                {"--linear", ""}};
  all["run"] = {{"--duration", ""},
                {"--rate", text_of(run.node.rate_hz)},
                {"--log", ""},
                {"--log-limit", std::to_string(run.node.log_limit_bytes >> 30) + "G"},
                {"--render", ""},
                {"--video", ""},
                {"--web", ""},
                {"--web-token", ""},
                {"--view", ""},
                {"--size", size(run.render_options.width, run.render_options.height)},
                {"--fps", kTwoDefaults},
                {"--trail", text_of(run.render_options.trail_s)},
                {"--site", ""},
                {"--application", ""}};
  all["snapshot"] = {{"--at", ""},
                     {"--view", ""},
                     {"--size", size(snapshot.width, snapshot.height)},
                     {"--out", ""},
                     {"--trail", text_of(snapshot.trail_s)}};
  all["inspect"] = group(inspect.network);
  all["inspect"].insert(all["inspect"].end(),
                        {{"--json", ""}, {"--duration", ""}, {"--exercise-id", ""}});
  all["record"] = group(record.network);
  all["record"].insert(all["record"].end(), {{"--out", ""}, {"--duration", ""}});
  all["replay"] = group(replay.network);
  all["replay"].insert(all["replay"].end(), {{"--ttl", std::to_string(replay.network.ttl)},
                                             {"--speed", text_of(replay.speed)}});
  all["trim"] = conditions;
  all["trim"].push_back({"--json", ""});
  all["modes"] = conditions;
  all["modes"].insert(all["modes"].end(), {{"--json", ""}, {"--matrices", ""}});
  all["plot"] = {{"--id", ""},
                 {"--out", plot.out.string()},
                 {"--linear", ""},
                 {"--exercise", ""},
                 {"--size", size(plot.width, plot.height)}};
  all["sweep"] = {{"--out", ""},  {"--jobs", ""},  {"--shard", ""}, {"--merge", ""},
                  {"--live", ""}, {"--quiet", ""}, {"--force", ""}};
  all["report"] = {};
  return all;
}

TEST(ToolsCommandLine, EachCommandsHelpNamesEveryOptionWithItsStructDefaultAndTwoExamples) {
  for (const auto& [command, options] : expected_options()) {
    SCOPED_TRACE(command);
    const testing::CommandResult help = run_disnode("help " + command);
    ASSERT_EQ(help.status, 0) << help.output;
    EXPECT_EQ(run_disnode(command + " --help").output, help.output);

    // the synopsis, then usage, the options and the examples
    EXPECT_NE(help.output.find("Usage: disnode " + command), std::string::npos) << help.output;
    const std::size_t examples = help.output.find("\nExamples:\n");
    ASSERT_NE(examples, std::string::npos) << help.output;
    std::size_t count = 0;
    for (std::size_t at = help.output.find("\n  disnode " + command + " ", examples);
         at != std::string::npos; at = help.output.find("\n  disnode " + command + " ", at + 1)) {
      ++count;
    }
    EXPECT_EQ(count, 2u) << help.output;

    for (const auto& [option, default_text] : options) {
      const std::string line = option_line(help.output, option);
      EXPECT_FALSE(line.empty()) << option << " is not in\n" << help.output;
      if (default_text == kTwoDefaults) continue;
      if (default_text.empty()) {
        EXPECT_EQ(line.find("(default "), std::string::npos) << line;
      } else {
        EXPECT_NE(line.find("(default " + default_text + ")"), std::string::npos)
            << option << " should say (default " << default_text << "): " << line;
      }
    }

    if (command == "run") {
      // --fps: rendered with --render, sent to the pages with --web
      const std::string fps = option_line(help.output, "--fps");
      EXPECT_NE(fps.find("--render (default " + text_of(RenderOptions{}.fps) + ")"),
                std::string::npos)
          << fps;
      EXPECT_NE(fps.find("--web (default " + text_of(WebOptions{}.fps) + ")"), std::string::npos)
          << fps;
    }

    // CLI11's type names and validator descriptions stay out of it
    for (const char* noise :
         {"TEXT", "UINT", "FLOAT", "INT:", ":SIZE", "kb(=1024b)", "REQUIRED", "Needs:", "NUMBER"}) {
      EXPECT_EQ(help.output.find(noise), std::string::npos) << noise << " in\n" << help.output;
    }
  }
}

TEST(ToolsCommandLine, HelpListsTheCommandsWithTheirSynopsesAndVersionPrintsTheVersion) {
  const testing::CommandResult help = run_disnode("help");
  ASSERT_EQ(help.status, 0) << help.output;
  EXPECT_EQ(run_disnode("--help").output, help.output);
  for (const auto& [command, options] : expected_options()) {
    EXPECT_TRUE(std::regex_search(help.output, std::regex("\n  " + command + " +[A-Z]")))
        << command << " has no synopsis in\n"
        << help.output;
  }

  const testing::CommandResult version = run_disnode("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_TRUE(std::regex_match(version.output, std::regex("disnode [0-9]+\\.[0-9]+\\.[0-9]+\n")))
      << version.output;

  const testing::CommandResult unknown = run_disnode("help flyy");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.output.find("unknown command 'flyy'"), std::string::npos) << unknown.output;
}

TEST(ToolsCommandLine, AMisspeltOptionGetsTheRightOneAndExitsTwo) {
  const std::pair<std::string, std::string> cases[] = {
      {"fly " + kA4 + " --duraton 5", "--duration"},
      {"trim " + kA4 + " --airsped 100", "--airspeed"},
      {"modes " + kA4 + " --flight-path 2", "--flight-path-deg"},
      {"run " + kA4 + " --durration=5", "--duration"},
      {"inspect --exercise-ID 3", "--exercise-id"},
      {"--versoin", "--version"},
  };
  for (const auto& [args, right] : cases) {
    const testing::CommandResult r = run_disnode(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("did you mean " + right + "?"), std::string::npos) << args << "\n"
                                                                               << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  }

  // nothing near: no guess
  const testing::CommandResult far = run_disnode("fly " + kA4 + " --zebra 5");
  EXPECT_EQ(far.status, 2);
  EXPECT_NE(far.output.find("has no option '--zebra'"), std::string::npos) << far.output;
  EXPECT_EQ(far.output.find("did you mean"), std::string::npos) << far.output;
}

TEST(ToolsCommandLine, AStrayArgumentIsNamedAsSuch) {
  for (const std::string& args :
       std::vector<std::string>{"modes " + kA4 + " 5", "trim " + kA4 + " 5", "fly 5"}) {
    const testing::CommandResult r = run_disnode(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("stray argument '5'"), std::string::npos) << args << "\n" << r.output;
    EXPECT_EQ(r.output.find("File does not exist"), std::string::npos) << r.output;
  }
}

TEST(ToolsCommandLine, ManageAsksForTheAddressesItsActionNeeds) {
  // the checks come before a socket is opened: nothing is sent
  const std::string exercise = kConfig + "/exercises/node_a.toml";
  const std::pair<std::string, std::string> cases[] = {
      {"remove", "manage remove needs --to SITE:APP:ENTITY"},
      {"create", "manage create needs --to SITE:APP:ENTITY (or SITE:APP"},
      {"remove --to 1:2", "manage remove --to 1:2: name the aircraft, SITE:APP:ENTITY"},
      {"freeze --to 1:2:3", "manage freeze --to 1:2:3: asks applications, SITE:APP"},
      {"create --to 1:2:0", "--to: expected SITE:APP or SITE:APP:ENTITY, each 1..65533"},
      {"create --to 1:2:3:4", "--to: expected SITE:APP or SITE:APP:ENTITY"},
      {"spawn", "expected start, freeze, resume, stop, create or remove, got 'spawn'"}};
  for (const auto& [args, expected] : cases) {
    const testing::CommandResult r = run_disnode("manage " + exercise + " " + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << args << "\n" << r.output;
  }
}

class ToolsCommandLineFiles : public testing::ScratchDirectoryTest {
 protected:
  ToolsCommandLineFiles() : ScratchDirectoryTest("cli") {}

  // a copy of a shipped exercise on a group and port of this test's own, its aircraft files
  // found where they are shipped
  fs::path exercise_copy(const std::string& name, const std::string& group, int port) const {
    std::string text = testing::read_file(kConfig + "/exercises/" + name);
    const auto replace = [&text](const std::string& from, const std::string& to) {
      const std::size_t at = text.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      text.replace(at, from.size(), to);
    };
    replace("\"../aircraft/", "\"" + kConfig + "/aircraft/");
    replace("group = \"239.1.2.3\"", "group = \"" + group + "\"");
    replace("port = 3000", "port = " + std::to_string(port));
    return file(name, text);
  }
};

TEST_F(ToolsCommandLineFiles, EveryFileWrittenMakesItsMissingFolders) {
  // fly --out and --pdus, snapshot --out, record --out
  const testing::CommandResult fly =
      run_disnode("fly " + kA4 + " --duration 1 --out " + (dir_ / "a/b/run.csv").string() +
                  " --pdus " + (dir_ / "c/d/run.pcap").string());
  EXPECT_EQ(fly.status, 0) << fly.output;
  EXPECT_EQ(testing::read_file(dir_ / "a/b/run.csv").rfind("t,id,x_n,", 0), 0u);
  EXPECT_TRUE(fs::is_regular_file(dir_ / "c/d/run.pcap"));

  const testing::CommandResult snapshot =
      run_disnode("snapshot " + kA4 + " --at 0 --view chase --size 64x48 --out " +
                  (dir_ / "e/f/frame.png").string());
  EXPECT_EQ(snapshot.status, 0) << snapshot.output;
  EXPECT_EQ(render::read_png(dir_ / "e/f/frame.png").width, 64);

  const testing::CommandResult record = run_disnode(
      "record --duration 0.2 --group " + own_group(1) + " --port " + std::to_string(own_port(1)) +
      " --interface 127.0.0.1 --out " + (dir_ / "g/h/capture.pcap").string());
  EXPECT_EQ(record.status, 0) << record.output;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "g/h/capture.pcap"));

  // a folder that cannot be made: under a file
  file("plain", "x");
  const testing::CommandResult under_a_file =
      run_disnode("fly " + kA4 + " --duration 1 --out " + (dir_ / "plain/run.csv").string());
  EXPECT_EQ(under_a_file.status, 2) << under_a_file.output;
  EXPECT_NE(under_a_file.output.find("error: --out " + (dir_ / "plain/run.csv").string() +
                                     ": cannot create the folder"),
            std::string::npos)
      << under_a_file.output;
}

TEST_F(ToolsCommandLineFiles, ACrowdIsAnOrdinaryNodeOfManyThatAListenerHearsWhole) {
  // a listener first, then a crowd of 300 under another site: the listener holds all 300
  const fs::path exercise = exercise_copy("node_b.toml", own_group(4), own_port(4));
  auto listener = std::async(std::launch::async, [&] {
    return run_disnode("run " + exercise.string() + " --duration 3.5 --site 5 --log " +
                       (dir_ / "listener").string());
  });
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const testing::CommandResult crowd =
      run_disnode("crowd " + exercise.string() + " --count 300 --area 20 --seed 3 --duration 1.5 " +
                  "--site 9 --log " + (dir_ / "crowd").string());
  ASSERT_EQ(crowd.status, 0) << crowd.output;
  ASSERT_EQ(listener.get().status, 0);

  const nlohmann::json c = nlohmann::json::parse(testing::read_file(dir_ / "crowd/summary.json"));
  ASSERT_EQ(c["local"].size(), 300u);
  EXPECT_EQ(c["local"][0]["marking"], "CROWD 1");
  EXPECT_EQ(c["local"][299]["entity"], 300);
  const nlohmann::json l =
      nlohmann::json::parse(testing::read_file(dir_ / "listener/summary.json"));
  std::size_t crowd_heard = 0;
  for (const nlohmann::json& r : l["remote"]) crowd_heard += r["site"] == 9 ? 1 : 0;
  EXPECT_EQ(crowd_heard, 300u);
}

TEST_F(ToolsCommandLineFiles, RunWithoutLogEndsWithASummaryAndWebStartsInAViewTheExerciseHas) {
  // node_b flies no piloted aircraft: the cockpit is not the default, and a summary ends it
  const fs::path exercise = exercise_copy("node_b.toml", own_group(2), own_port(2));
  const testing::CommandResult r = run_disnode(
      "run " + exercise.string() + " --duration 1 --web 127.0.0.1:" + std::to_string(own_port(3)));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::smatch summary = [&r] {
    std::smatch m;
    std::regex_search(r.output, m,
                      std::regex("run: ([0-9]+) frames in [0-9.]+ s \\(([0-9]+) late, ([0-9]+) "
                                 "skipped\\); ([0-9]+) PDUs sent .* received from ([0-9]+) "
                                 "remote entities"));
    return m;
  }();
  ASSERT_FALSE(summary.empty()) << r.output;
  EXPECT_GE(std::stoi(summary[1]), 55);  // 60 Hz for 1 s, the first frame included
  EXPECT_GE(std::stoi(summary[4]), 2);   // each Navion's first PDU
  EXPECT_EQ(r.output.find("needs a piloted aircraft"), std::string::npos) << r.output;

  // with --log, the summary is in the folder instead
  const testing::CommandResult logged =
      run_disnode("run " + exercise.string() + " --duration 0.2 --log " + (dir_ / "log").string());
  ASSERT_EQ(logged.status, 0) << logged.output;
  EXPECT_EQ(logged.output.find("run: "), std::string::npos) << logged.output;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "log/summary.json"));
}

TEST(ToolsRunSummary, SaysEachCountOfTheSummaryInWordsThatAgreeWithTheNumber) {
  Json summary = {{"duration_s", 2.0},   {"frames", 120},      {"late_frames", 1},
                  {"frames_skipped", 0}, {"pdus_sent", 1},     {"send_errors", 0},
                  {"pdus_received", 7},  {"entities_seen", 1}, {"entities_present", 0},
                  {"malformed", 1},      {"dropped", 3}};
  std::string text = run_summary(summary);
  EXPECT_NE(text.find("120 frames in 2.0 s (1 late, 0 skipped)"), std::string::npos) << text;
  EXPECT_NE(text.find("1 PDU sent"), std::string::npos) << text;
  EXPECT_NE(text.find("7 received from 1 remote entity (0 at the end)"), std::string::npos) << text;
  EXPECT_NE(text.find("1 malformed datagram, 3 dropped"), std::string::npos) << text;
  EXPECT_EQ(text.find("conflict"), std::string::npos) << text;

  summary["identity_conflicts"] = 2;
  text = run_summary(summary);
  EXPECT_NE(text.find("2 identity conflicts"), std::string::npos) << text;
  EXPECT_EQ(text.find('\n'), std::string::npos) << text;  // one paragraph
}

TEST(ToolsRunSummary, DefaultViewIsOneTheExerciseHas) {
  EXPECT_EQ(default_view(config::load_exercise(kConfig + "/exercises/a4_solo.toml")),
            render::View::cockpit);
  EXPECT_EQ(default_view(config::load_exercise(kConfig + "/exercises/node_b.toml")),
            render::View::chase);
  EXPECT_EQ(
      default_view(config::load_exercise(DISNODE_SOURCE_DIR "/tests/integration/listener.toml")),
      render::View::map);
}

// a summary.json as `disnode run --log` writes it, of the keys the report reads
Json node_summary(int site, const std::vector<std::pair<int, std::string>>& local,
                  const std::vector<std::array<int, 3>>& remote) {
  Json s = {
      {"site", site},           {"application", 1},       {"duration_s", 10.0},
      {"frames", 600},          {"late_frames", 2},       {"frames_skipped", 0},
      {"pdus_sent", 20},        {"send_errors", 0},       {"pdus_received", 30},
      {"malformed", 0},         {"dropped", 0},           {"send_reasons", {{"heartbeat", 4}}},
      {"local", Json::array()}, {"remote", Json::array()}};
  for (const auto& [entity, marking] : local) {
    s["local"].push_back({{"entity", entity}, {"marking", marking}, {"pdus_sent", 10}});
  }
  for (const auto& [r_site, r_application, r_entity] : remote) {
    s["remote"].push_back({{"site", r_site},
                           {"application", r_application},
                           {"entity", r_entity},
                           {"dr_error",
                            {{"samples", 4},
                             {"position_rms_m", 0.5},
                             {"position_max_m", 1.0},
                             {"orientation_rms_deg", 0.25},
                             {"orientation_max_deg", 0.5}}}});
  }
  return s;
}

class ToolsReport : public testing::ScratchDirectoryTest {
 protected:
  ToolsReport() : ScratchDirectoryTest("report") {}
  std::string folder(const std::string& name, const Json& summary) const {
    fs::create_directories(dir_ / name);
    std::ofstream(dir_ / name / "summary.json") << summary.dump();
    return (dir_ / name).string();
  }
};

TEST_F(ToolsReport, SaysWhoSawWhomAndExitsOneWhenANodeMissedAnAircraft) {
  const std::string a = folder("node_a", node_summary(1, {{1, "SKYHAWK 1"}}, {{2, 1, 2}}));
  const std::string b = folder("node_b", node_summary(2, {{2, "NAVION 2"}}, {{1, 1, 1}}));
  const testing::CommandResult both = run_disnode("report " + a + " " + b);
  EXPECT_EQ(both.status, 0) << both.output;
  EXPECT_TRUE(std::regex_search(both.output, std::regex("node_a \\(site 1\\) +own +seen")))
      << both.output;
  EXPECT_TRUE(std::regex_search(both.output, std::regex("node_b \\(site 2\\) +seen +own")))
      << both.output;
  // each aircraft: 10 PDUs in 10 s, and the error its one viewer measured
  EXPECT_TRUE(std::regex_search(
      both.output, std::regex("SKYHAWK 1 +node_a +1.00 +0.500 m +1.000 m +0.25 deg +0.50 deg +4")))
      << both.output;
  EXPECT_NE(both.output.find("2 nodes, 2 aircraft"), std::string::npos) << both.output;
  EXPECT_NE(both.output.find("every node saw every other node's aircraft"), std::string::npos);

  // node_c saw nobody
  const std::string c = folder("node_c", node_summary(3, {{3, "B747 3"}}, {}));
  const testing::CommandResult three = run_disnode("report " + a + " " + b + " " + c);
  EXPECT_EQ(three.status, 1) << three.output;
  EXPECT_NE(three.output.find("node_c never saw SKYHAWK 1"), std::string::npos) << three.output;
  EXPECT_NE(three.output.find("node_a never saw B747 3"), std::string::npos) << three.output;
}

TEST_F(ToolsReport, BadFoldersExitTwoNamingTheFileAndKey) {
  const std::string a = folder("node_a", node_summary(1, {{1, "A"}}, {}));
  Json no_frames = node_summary(2, {{2, "B"}}, {});
  no_frames.erase("frames");
  const std::string b = folder("node_b", no_frames);
  const testing::CommandResult missing_key = run_disnode("report " + a + " " + b);
  EXPECT_EQ(missing_key.status, 2) << missing_key.output;
  EXPECT_NE(missing_key.output.find("node_b/summary.json: no key 'frames'"), std::string::npos)
      << missing_key.output;

  const testing::CommandResult no_folder =
      run_disnode("report " + a + " " + (dir_ / "nowhere").string());
  EXPECT_EQ(no_folder.status, 2) << no_folder.output;
  EXPECT_NE(no_folder.output.find((dir_ / "nowhere/summary.json").string()), std::string::npos)
      << no_folder.output;

  std::ofstream(dir_ / "node_b/summary.json") << "{\"site\": ";
  const testing::CommandResult not_json = run_disnode("report " + a + " " + b);
  EXPECT_EQ(not_json.status, 2) << not_json.output;
  EXPECT_NE(not_json.output.find("summary.json: not JSON"), std::string::npos) << not_json.output;
}

}  // namespace
}  // namespace disnode::node
