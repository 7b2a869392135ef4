// prism3d: one executable, git-style subcommands (docs/architecture.md#commands).
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "app/command.hpp"
#include "core/common/error.hpp"

namespace prism3d::app {
std::vector<Command>& command_registry() {
  static std::vector<Command> commands;
  return commands;
}
}  // namespace prism3d::app

namespace {

void print_help() {
  auto& cmds = prism3d::app::command_registry();
  std::sort(cmds.begin(), cmds.end(), [](auto& a, auto& b) { return a.name < b.name; });
  std::printf(
      "prism3d - sharp 3D Gaussian scenes from motion-blurred photos\n\n"
      "usage: prism3d <command> [options]   (prism3d <command> --help for details)\n\n"
      "commands:\n");
  for (const auto& c : cmds) std::printf("  %-12s %s\n", c.name.c_str(), c.summary.c_str());
  std::printf("\ncommon options: --quiet, --verbose, --threads N\n");
}

// libgomp reads its wait policy once, when it is loaded, and by default spins idle workers, which
// on a loaded machine slows training several times and starves the studio's GUI thread
// (docs/benchmarks.md#measurements-behind-the-codes-choices). Unless the user chose a policy,
// run again with passive waiting.
void prefer_passive_openmp(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
  ::setenv("OMP_WAIT_POLICY", "passive", 1);
  ::execv("/proc/self/exe", argv);  // returns only on failure: carry on with the default policy
}

}  // namespace

int main(int argc, char** argv) {
  using namespace prism3d::app;
  prefer_passive_openmp(argv);
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h" ||
      std::string(argv[1]) == "help") {
    print_help();
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  auto& cmds = command_registry();
  auto it = std::find_if(cmds.begin(), cmds.end(), [&](const Command& c) { return c.name == name; });
  if (it == cmds.end()) {
    std::fprintf(stderr, "prism3d: unknown command '%s' (see prism3d --help)\n", name.c_str());
    return 2;
  }
  try {
    Args args(std::vector<std::string>(argv + 2, argv + argc));
    if (args.wants_help()) {
      std::printf("%s\n", it->usage.c_str());
      return 0;
    }
    return it->run(args);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "prism3d %s: %s\n%s\n", name.c_str(), e.what(), it->usage.c_str());
    return 2;
  } catch (const prism3d::Error& e) {
    std::fprintf(stderr, "prism3d %s: error: %s\n", name.c_str(), e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prism3d %s: error: %s\n", name.c_str(), e.what());
    return 1;
  }
}
