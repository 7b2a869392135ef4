// docs/cli.md is `prism3d help --markdown`: this test regenerates it and fails when they differ.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "app/command.hpp"

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CliDoc, DocsCliMdIsTheGeneratedHelp) {
  const std::string path = std::string(PRISM3D_TESTS_DIR) + "/../docs/cli.md";
  const std::string committed = read_file(path);
  ASSERT_FALSE(committed.empty()) << path << " is missing";
  const std::string regenerate = "; regenerate it: build/app/prism3d help --markdown > docs/cli.md";
  if (prism3d::app::find_command("view")) {  // the studio build: the whole file
    EXPECT_EQ(committed, prism3d::app::commands_markdown()) << path << " is out of date" << regenerate;
    return;
  }
  // Without the studio, view and screenshot are absent here: every command this build has must match.
  for (const auto& c : prism3d::app::commands()) {
    const std::string section = "\n## prism3d " + c.name + "\n\n" + c.summary + "\n\n```text\n" + c.usage + "\n```\n";
    EXPECT_NE(committed.find(section), std::string::npos) << "section of " << c.name << " differs" << regenerate;
  }
}

std::string run(const std::string& args, int* status) {
  const std::string cmd = std::string(PRISM3D_BINARY_DIR) + "/app/prism3d " + args + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  *status = pclose(p);
  return out;
}

// The real executable: `prism3d --help` and `prism3d NAME --help` print the table's texts.
TEST(CliDoc, TheExecutablePrintsTheTable) {
  int status = -1;
  EXPECT_EQ(run("--help", &status), prism3d::app::commands_help());
  EXPECT_EQ(status, 0);
  for (const auto& c : prism3d::app::commands()) {
    EXPECT_EQ(run(c.name + " --help", &status), c.usage + "\n") << c.name;
    EXPECT_EQ(status, 0) << c.name;
  }
  EXPECT_EQ(run("help --markdown", &status), prism3d::app::commands_markdown());
  run("no-such-command", &status);
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

// Every command's --help is its usage; the usage of train carries the table's defaults.
TEST(CliDoc, TrainHelpPrintsTheDefaultsOfTheStruct) {
  const auto* train = prism3d::app::find_command("train");
  ASSERT_NE(train, nullptr);
  EXPECT_NE(train->usage.find("--iters N             iterations (7000)"), std::string::npos) << train->usage;
  EXPECT_NE(train->usage.find("--pose-lr LR          trajectory Adam lr, decays x0.01 (0.005)"), std::string::npos);
}

}  // namespace
