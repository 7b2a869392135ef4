// prism3d: one executable, git-style subcommands (app/command_table.cpp, docs/cli.md).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "app/command.hpp"
#include "core/common/error.hpp"

namespace {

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
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h" || std::string(argv[1]) == "help") {
    // `prism3d help --markdown`: docs/cli.md.
    const bool markdown = argc == 3 && std::string(argv[1]) == "help" && std::string(argv[2]) == "--markdown";
    std::fputs((markdown ? commands_markdown() : commands_help()).c_str(), stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  const Command* it = find_command(name);
  if (!it) {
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
