#include <gtest/gtest.h>

#include <set>
#include <string>

#include "app/command.hpp"
#include "app/commands/train_options.hpp"
#include "core/io/json.hpp"

namespace {

using namespace prism3d;
using prism3d::app::Args;
using prism3d::app::UsageError;

TEST(CommandTable, EveryCommandHasANameSummaryUsageAndEntryOnce) {
  std::set<std::string> names;
  for (const auto& c : app::commands()) {
    SCOPED_TRACE(c.name);
    EXPECT_FALSE(c.name.empty());
    EXPECT_FALSE(c.summary.empty());
    EXPECT_EQ(c.summary.find('\n'), std::string::npos) << "a summary is one line";
    EXPECT_EQ(c.usage.rfind("usage: prism3d " + c.name, 0), 0u) << c.usage;
    EXPECT_TRUE(static_cast<bool>(c.run));
    EXPECT_TRUE(names.insert(c.name).second) << "listed twice";
    EXPECT_EQ(app::find_command(c.name), &c);
  }
  for (const char* name : {"bench", "blur", "demo", "edi", "eval", "info", "init", "render", "synth", "train"})
    EXPECT_TRUE(names.count(name)) << name;
  EXPECT_EQ(app::find_command("nope"), nullptr);
}

TEST(CommandTable, HelpListsEveryCommandInOrder) {
  const std::string help = app::commands_help();
  size_t at = 0;
  for (const auto& c : app::commands()) {
    const size_t next = help.find("\n  " + c.name + " ", at);
    ASSERT_NE(next, std::string::npos) << c.name << " missing or out of order in:\n" << help;
    EXPECT_NE(help.find(c.summary, next), std::string::npos);
    at = next;
  }
}

// The command line is read into the struct the table names; the help prints the struct's defaults.
TEST(TrainOptions, TableDrivesParserHelpAndDefaults) {
  Args a({"--iters", "12", "--densify", "adc", "--traj", "linear", "--recentre", "--seed", "7", "--bg", "white",
          "--backend", "cpu", "--pose-lr", "0.01"});
  const train::TrainConfig c = app::parse_train_options(a);
  EXPECT_NO_THROW(a.finish());
  EXPECT_EQ(c.iterations, 12);
  EXPECT_EQ(c.densify, train::Densify::kAdc);
  EXPECT_EQ(c.traj, math::TrajectoryKind::kLinear);
  EXPECT_TRUE(c.recentre);
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.bg, train::BackgroundMode::kWhite);
  EXPECT_EQ(c.backend, render::Backend::kCpu);
  EXPECT_EQ(c.pose_lr, 0.01);
  const std::string help = app::train_options_help();
  EXPECT_NE(help.find("--iters N             iterations (7000)\n"), std::string::npos) << help;
  EXPECT_NE(help.find("densification strategy: mcmc | adc (mcmc)"), std::string::npos) << help;
  EXPECT_NE(help.find("--backend NAME        rasterizer: cpu | vulkan | auto (cpu)"), std::string::npos) << help;
  train::TrainConfig d;
  d.iterations = 3000;
  EXPECT_NE(app::train_options_help(d).find("iterations (3000)"), std::string::npos);
}

TEST(TrainOptions, UnknownChoicesAndBadRangesAreUsageErrors) {
  auto message = [](std::vector<std::string> tokens) -> std::string {
    Args a(std::move(tokens));
    try {
      app::parse_train_options(a);
    } catch (const UsageError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message({"--densify", "fast"}), "--densify: unknown value 'fast' (mcmc | adc)");
  EXPECT_EQ(message({"--init", "magic"}), "--init: unknown value 'magic' (builtin | colmap | import | gt-oracle)");
  EXPECT_EQ(message({"--traj", "wobbly"}), "--traj: unknown value 'wobbly' (bezier | spline | linear | static)");
  EXPECT_EQ(message({"--bg", "grey"}), "--bg: unknown value 'grey' (random | black | white)");
  EXPECT_EQ(message({"--backend", "cuda"}), "--backend: unknown value 'cuda' (cpu | vulkan | auto)");
  EXPECT_EQ(message({"--iters", "many"}), "--iters: expects an integer, got 'many'");
  EXPECT_EQ(message({"--min-init-points", "-1"}), "--min-init-points must be >= 0 (0: use the SfM cloud as it is)");
  EXPECT_EQ(message({"--straight-warmup", "2"}), "--straight-warmup must be in [0, 1]");
  EXPECT_EQ(message({"--events", "--init", "import"}),
            "--events initializes from the EDI images: use --init builtin or colmap");
}

// view and screenshot own --backend (their GL context): the train options leave it to them.
TEST(TrainOptions, SkippedFlagsAreLeftToTheCommand) {
  Args a({"--backend", "egl", "--iters", "5"});
  const train::TrainConfig c = app::parse_train_options(a, {}, {"backend"});
  EXPECT_EQ(c.iterations, 5);
  EXPECT_EQ(a.get_or("backend", ""), "egl");
  EXPECT_NO_THROW(a.finish());
}

// The keys and order of config.json are what they were before the table (plus "backend").
TEST(TrainOptions, ConfigJsonKeysAndRoundTrip) {
  train::TrainConfig c;
  c.scene = "s";
  c.densify = train::Densify::kAdc;
  c.init = train::InitSource::kGtOracle;
  c.seed = 42;
  c.pose_lr = 1e-3;
  const io::Json j = train::config_to_json(c);
  std::string keys;
  for (const auto& [k, v] : j.as_object()) keys += k + " ";
  EXPECT_EQ(keys,
            "scene out iterations downsample max_train_side virtual_views backward_views traj control_points recentre "
            "densify cap_max "
            "min_init_points max_gaussians max_image_mb init events event_loss event_c event_weight init_model "
            "sh_degree seed threads checkpoint_every eval_every publish_every pose_lr straight_warmup "
            "nvs_pose_steps bg backend ");
  EXPECT_EQ(j.at("densify").as_string(), "adc");
  EXPECT_EQ(j.at("init").as_string(), "gt-oracle");
  EXPECT_EQ(j.at("traj").as_string(), "bezier");
  const train::TrainConfig back = train::config_from_json(j);
  EXPECT_EQ(io::dump_json(train::config_to_json(back)), io::dump_json(j));
  EXPECT_THROW(train::config_from_json(io::parse_json(R"({"densify": "fast"})")), Error);
  try {
    train::config_from_json(io::parse_json(R"({"iterations": "many"})"));
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("config key 'iterations'"), std::string::npos) << e.what();
  }
  // An old config.json (no "backend") still loads.
  EXPECT_EQ(train::config_from_json(io::parse_json(R"({"iterations": 5})")).backend, render::Backend::kCpu);
}

}  // namespace
