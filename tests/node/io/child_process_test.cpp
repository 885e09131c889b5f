// The Python the program starts (node/child_process.hpp) runs isolated: a matplotlib.py in the
// working folder, or in a folder named by PYTHONPATH, is not what `disnode plot` and `disnode
// sweep` import; and a script that fails says what failed.

#include "node/io/child_process.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/node/command.hpp"

namespace disnode::node {
namespace {

namespace fs = std::filesystem;

class IsolatedPython : public testing::ScratchDirectoryTest {
 protected:
  IsolatedPython() : ScratchDirectoryTest("isolated_python") {}

  // a working folder and a PYTHONPATH folder, each with a matplotlib.py that leaves a marker
  void SetUp() override {
    ScratchDirectoryTest::SetUp();
    work_ = dir_ / "work";
    path_ = dir_ / "pythonpath";
    for (const fs::path& folder : {work_, path_}) {
      fs::create_directories(folder);
      std::ofstream(folder / "matplotlib.py")
          << "open(" << (folder / "ran").string().insert(0, "'").append("'") << ", 'w')\n";
    }
  }

  // `disnode ARGS` from the working folder, with PYTHONPATH set; its exit status
  int run_from_work(const std::string& args) const {
    const std::string command = "cd '" + work_.string() + "' && PYTHONPATH='" + path_.string() +
                                "' " DISNODE_BIN_DIR "/disnode " + args + " 2>&1";
    std::FILE* p = popen(command.c_str(), "r");
    if (p == nullptr) return -1;
    char buffer[512];
    while (std::fread(buffer, 1, sizeof buffer, p) > 0) {
    }
    const int status = pclose(p);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  // a sweep of one configuration: one scripted A-4 for 5 s
  fs::path small_sweep() const {
    return file("s.toml", "[exercise]\naircraft_files = [\"" DISNODE_SOURCE_DIR
                          "/config/aircraft/a4.dat\"]\n[[aircraft]]\nid = 1\nstatus = 1\n"
                          "position_ned_m = [0.0, 0.0, -3000.0]\nairspeed_mps = 200.0\n"
                          "bank_deg = 20.0\n[sweep]\nduration_s = 5\n");
  }

  void expect_neither_ran() const {
    EXPECT_FALSE(fs::exists(work_ / "ran")) << "the working folder's matplotlib.py ran";
    EXPECT_FALSE(fs::exists(path_ / "ran")) << "PYTHONPATH's matplotlib.py ran";
  }

  fs::path work_, path_;
};

TEST_F(IsolatedPython, PlotDoesNotImportTheWorkingFoldersModules) {
  const fs::path run = dir_ / "run.csv";
  ASSERT_EQ(testing::run_disnode("fly " DISNODE_SOURCE_DIR
                                 "/config/exercises/a4_solo.toml --duration 2 --out " +
                                 run.string())
                .status,
            0);
  EXPECT_EQ(run_from_work("plot " + run.string() + " --out " + (dir_ / "plots").string()), 0);
  EXPECT_TRUE(fs::exists(dir_ / "plots" / "aircraft_1.png"));
  expect_neither_ran();
}

TEST_F(IsolatedPython, SweepDoesNotImportTheWorkingFoldersModules) {
  const fs::path scenario = small_sweep();
  EXPECT_EQ(
      run_from_work("sweep " + scenario.string() + " --quiet --out " + (dir_ / "sweep").string()),
      0);
  EXPECT_TRUE(fs::exists(dir_ / "sweep" / "report.md"));
  expect_neither_ran();
}

TEST_F(IsolatedPython, ASweepReportThatFailsIsNotBlamedOnMatplotlib) {
  const fs::path scenario = small_sweep();
  const fs::path python = dir_ / "python";
  std::ofstream(python) << "#!/bin/sh\nexit 1\n";
  fs::permissions(python, fs::perms::owner_all);
  const std::string command = "DISNODE_PYTHON=" + python.string() +
                              " " DISNODE_BIN_DIR "/disnode sweep " + scenario.string() +
                              " --quiet --out " + (dir_ / "sweep").string() + " 2>&1";
  std::FILE* p = popen(command.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string output;
  char buffer[512];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, p)) > 0;) output.append(buffer, n);
  const int status = pclose(p);
  EXPECT_EQ(WEXITSTATUS(status), 1) << output;
  EXPECT_NE(output.find("the report (node/sweep_report.py) failed: " + python.string() +
                        " exited with status 1"),
            std::string::npos)
      << output;
  EXPECT_EQ(output.find("matplotlib"), std::string::npos) << output;
}

}  // namespace
}  // namespace disnode::node
