// Every entry point that trains initialises the same way: `train --init builtin` reaches the SfM
// with the user's init flags and --threads, and `view --events`, `train --events` and
// `demo --events` run the EDI initialisation (PRISM3D-E) in core, identically.
#include <gtest/gtest.h>

#include <cstdlib>

#include "tests/reliability/reliability_util.hpp"

namespace prism3d::reliability {
namespace {

bool has_display() {
  const char* d = std::getenv("DISPLAY");
  return d && *d;
}

// The line the SfM logs with --verbose before it starts: every option it runs with.
std::string sfm_options_line(const std::string& output) {
  const auto at = output.find("[init] options: ");
  if (at == std::string::npos) return "";
  return output.substr(at, output.find('\n', at) - at);
}

TEST(InitEntryPoints, TrainInitBuiltinReachesTheSfmWithTheUsersFlags) {
  Scratch dir;
  make_tiny_scene(dir / "scene", 4, 64, 48);
  const std::vector<std::string> train = {"train",    (dir / "scene").string(), "--init", "builtin",          "--iters",
                                          "0",        "--downsample",           "1",      "--nvs-pose-steps", "0",
                                          "--verbose"};
  std::vector<std::string> flagged = train;
  flagged.insert(flagged.end(), {"--out", (dir / "a").string(), "--threads", "1", "--heavy-pass", "presmooth"});
  const ChildResult r = run_prism3d(flagged, dir / "a.log");
  const std::string line = sfm_options_line(r.output);
  ASSERT_FALSE(line.empty()) << r.output;
  EXPECT_NE(line.find(" threads=1 "), std::string::npos) << line;
  EXPECT_NE(line.find(" heavy_blur.pass=presmooth "), std::string::npos) << line;
  // Without the flags the SfM runs with its defaults, so the check above can fail.
  std::vector<std::string> plain = train;
  plain.insert(plain.end(), {"--out", (dir / "b").string()});
  const std::string defaults = sfm_options_line(run_prism3d(plain, dir / "b.log").output);
  EXPECT_NE(defaults.find(" threads=2 "), std::string::npos) << defaults;
  EXPECT_NE(defaults.find(" heavy_blur.pass=paths "), std::string::npos) << defaults;
}

TEST(InitEntryPoints, BadInitFlagIsAUsageErrorNamingIt) {
  Scratch dir;
  make_tiny_scene(dir / "scene", 3);
  const ChildResult r = run_prism3d(
      {"train", (dir / "scene").string(), "--out", (dir / "run").string(), "--grid", "1", "--quiet"}, dir / "log");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--grid"), std::string::npos) << r.output;
}

// A small room with events that the builtin SfM registers from its EDI images.
fs::path synth_event_scene(const Scratch& dir) {
  const ChildResult s = run_prism3d({"synth", "--out", (dir / "synth").string(), "--preset", "room", "--views", "8",
                                     "--levels", "3", "--size", "160x120", "--test-views", "0", "--events", "--quiet"},
                                    dir / "synth.log");
  EXPECT_EQ(s.exit_code, 0) << s.output;
  return dir / "synth" / "room_L3";
}

bool same_bytes(const fs::path& a, const fs::path& b) {
  const std::string x = read_text(a), y = read_text(b);
  return !x.empty() && x == y;
}

TEST(InitEntryPoints, ViewAndTrainWithEventsInitialiseIdentically) {
  if (!has_display()) GTEST_SKIP() << "synth needs an X display (run under xvfb-run)";
  Scratch dir;
  const fs::path scene = synth_event_scene(dir);
  ASSERT_TRUE(fs::is_directory(scene / "events"));
  const std::vector<std::string> common = {"--events", "--iters", "0", "--downsample", "1", "--nvs-pose-steps", "0"};
  std::vector<std::string> train = {"train", scene.string(), "--out", (dir / "train").string(), "--quiet"};
  train.insert(train.end(), common.begin(), common.end());
  const ChildResult t = run_prism3d(train, dir / "train.log");
  ASSERT_EQ(t.exit_code, 0) << t.output;
  const ChildResult help = run_prism3d({"view", "--help"}, dir / "help.log");
  if (help.exit_code != 0) GTEST_SKIP() << "this build has no studio (`view`)";
  // The studio's trainer loads the scene (and initialises) while the frames are drawn, and the
  // run folder gets the initial model before any training step.
  std::vector<std::string> view = {"view",      scene.string(), "--out",    (dir / "view").string(),
                                   "--backend", "osmesa",       "--frames", "1",
                                   "--size",    "320x200"};
  view.insert(view.end(), common.begin(), common.end());
  const ChildResult v = run_prism3d(view, dir / "view.log");
  ASSERT_EQ(v.exit_code, 0) << v.output;
  EXPECT_TRUE(fs::exists(dir / "train" / "edi" / "edi.json"));
  EXPECT_TRUE(fs::exists(dir / "view" / "edi" / "edi.json")) << v.output;
  for (const char* f : {"cameras.bin", "images.bin", "points3D.bin"})
    EXPECT_TRUE(same_bytes(dir / "train" / "sparse" / f, dir / "view" / "sparse" / f)) << f << "\n" << v.output;
  // ... and the EDI images, not the blurry ones, are what they initialised from.
  std::vector<std::string> blurry = {"train", scene.string(), "--out", (dir / "blurry").string(), "--quiet", "--iters",
                                     "0",     "--downsample", "1",     "--nvs-pose-steps",        "0"};
  ASSERT_EQ(run_prism3d(blurry, dir / "blurry.log").exit_code, 0);
  EXPECT_FALSE(same_bytes(dir / "train" / "sparse" / "images.bin", dir / "blurry" / "sparse" / "images.bin"));
}

TEST(InitEntryPoints, DemoWithEventsRunsTheEdiInitialisation) {
  if (!has_display()) GTEST_SKIP() << "synth needs an X display (run under xvfb-run)";
  Scratch dir;
  const ChildResult r = run_prism3d({"demo", "--out", (dir / "demo").string(), "--headless", "--events", "--views", "8",
                                     "--level", "3", "--iters", "0", "--nvs-pose-steps", "0"},
                                    dir / "demo.log");
  EXPECT_TRUE(fs::exists(dir / "demo" / "run" / "edi" / "edi.json")) << r.output;
  EXPECT_NE(r.output.find("initialized from EDI images"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace prism3d::reliability
