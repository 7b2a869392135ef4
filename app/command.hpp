#pragma once
// Git-style subcommands: each file in app/commands/ registers one with PRISM3D_COMMAND.
// Exit codes: 0 success, 1 user error (bad file, bad value), 2 usage error.
#include <functional>
#include <string>
#include <vector>

#include "app/args.hpp"

namespace prism3d::app {

struct Command {
  std::string name;     // "info", "bench raster" is "bench" with its own dispatch
  std::string summary;  // one line for `prism3d --help`
  std::string usage;    // full help text for `prism3d NAME --help`
  std::function<int(Args&)> run;
};

std::vector<Command>& command_registry();

struct CommandRegistrar {
  explicit CommandRegistrar(Command c) { command_registry().push_back(std::move(c)); }
};

}  // namespace prism3d::app

#define PRISM3D_CONCAT_INNER(a, b) a##b
#define PRISM3D_CONCAT(a, b) PRISM3D_CONCAT_INNER(a, b)
#define PRISM3D_COMMAND(...) \
  static ::prism3d::app::CommandRegistrar PRISM3D_CONCAT(prism3d_cmd_, __LINE__)(::prism3d::app::Command{__VA_ARGS__})
