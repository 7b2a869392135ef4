#pragma once
// The entry point and --help text of every subcommand, one pair per app/commands/<name>.cpp;
// app/command_table.cpp lists them.
#include <string>

#include "app/args.hpp"

namespace prism3d::app {

int bench_command(Args& a);
std::string bench_usage();
int blur_command(Args& a);
std::string blur_usage();
int demo_command(Args& a);
std::string demo_usage();
int edi_command(Args& a);
std::string edi_usage();
int eval_command(Args& a);
std::string eval_usage();
int info_command(Args& a);
std::string info_usage();
int init_command(Args& a);
std::string init_usage();
int render_command(Args& a);
std::string render_usage();
int synth_command(Args& a);
std::string synth_usage();
int train_command(Args& a);
std::string train_usage();
// Studio build only (PRISM3D_GUI): they need ui/ and a GL context.
int screenshot_command(Args& a);
std::string screenshot_usage();
int view_command(Args& a);
std::string view_usage();

}  // namespace prism3d::app
