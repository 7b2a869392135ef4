#pragma once
// Git-style subcommands, listed in one table (app/command_table.cpp) as COLMAP's exe/colmap.cc
// does; each app/commands/<name>.cpp gives its entry point and usage (app/commands/commands.hpp).
// Exit codes: 0 success, 1 user error (bad file, bad value), 2 usage error.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "app/args.hpp"

namespace prism3d::app {

struct Command {
  std::string name;     // "info"; "bench raster" is "bench" with its own dispatch
  std::string summary;  // one line for `prism3d --help`
  std::string usage;    // full help text for `prism3d NAME --help`
  std::function<int(Args&)> run;
};

// Every command of this build (view and screenshot need the studio build), sorted by name.
const std::vector<Command>& commands();
const Command* find_command(std::string_view name);

// `prism3d --help`.
std::string commands_help();
// docs/cli.md: commands_help() and every command's usage (`prism3d help --markdown`).
std::string commands_markdown();

}  // namespace prism3d::app
