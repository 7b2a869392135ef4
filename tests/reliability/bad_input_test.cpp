// Bad input end to end: every case of kBadInputs runs the real `prism3d` CLI on a broken file or
// folder and must end with exit code 1 (never a crash) and one error line that names the file and
// what is wrong. With PRISM3D_BAD_INPUT_TABLE=FILE the outcomes are written as a Markdown table
// (docs/reliability.md holds the current one).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>

#include "core/io/events.hpp"
#include "core/io/npy.hpp"
#include "core/io/ply.hpp"
#include "core/train/checkpoint.hpp"
#include "tests/reliability/reliability_util.hpp"

namespace prism3d::reliability {
namespace {

struct BadInput {
  const char* name;     // the kind of bad input
  const char* command;  // the CLI command it goes through
  // Builds the broken input under DIR (a fresh copy of the tiny scene is at DIR/scene; for the
  // `train --resume` and `eval` cases a finished 4-iteration run at DIR/run) and returns the
  // arguments after "prism3d".
  std::function<std::vector<std::string>(const fs::path& dir)> setup;
  std::vector<std::string> fragments;  // must all appear in the first error line
  int exit_code = 1;
};

std::vector<std::string> train_on(const fs::path& scene, const fs::path& out) {
  return {"train",
          scene.string(),
          "--out",
          out.string(),
          "--init",
          "import",
          "--iters",
          "4",
          "--downsample",
          "1",
          "--virtual-views",
          "2",
          "--control-points",
          "3",
          "--threads",
          "1",
          "--cap-max",
          "200",
          "--nvs-pose-steps",
          "0",
          "--quiet"};
}

void truncate_file(const fs::path& p, double keep) {
  const std::string s = read_text(p);
  write_text(p, s.substr(0, static_cast<size_t>(s.size() * keep)));
}

const std::vector<BadInput>& bad_inputs() {
  static const std::vector<BadInput> cases = {
      {"path that does not exist",
       "info",
       [](const fs::path& d) {
         return std::vector<std::string>{"info", (d / "nope.ply").string()};
       },
       {"nope.ply"}},
      {"scene folder that does not exist",
       "train",
       [](const fs::path& d) { return train_on(d / "no_scene", d / "out"); },
       {"no_scene"}},
      {"empty scene folder",
       "train",
       [](const fs::path& d) {
         fs::create_directories(d / "empty");
         return train_on(d / "empty", d / "out");
       },
       {"empty", "sparse"}},
      {"images/ without images",
       "info",
       [](const fs::path& d) {
         fs::create_directories(d / "noimg/images");
         return std::vector<std::string>{"info", (d / "noimg").string()};
       },
       {"images", "no PNG or JPEG"}},
      {"truncated COLMAP images.bin",
       "info",
       [](const fs::path& d) {
         truncate_file(d / "scene/sparse/0/images.bin", 0.6);
         return std::vector<std::string>{"info", (d / "scene/sparse/0").string()};
       },
       {"images.bin", "byte offset 0", "bytes are left"}},
      {"truncated COLMAP points3D.bin",
       "train",
       [](const fs::path& d) {
         truncate_file(d / "scene/sparse/0/points3D.bin", 0.5);
         return train_on(d / "scene", d / "out");
       },
       {"points3D.bin", "byte offset 0", "bytes are left"}},
      {"truncated COLMAP images.txt",
       "info",
       [](const fs::path& d) {
         io::write_colmap_model_text(io::read_colmap_model(d / "scene/sparse/0"), d / "txt");
         truncate_file(d / "txt/images.txt", 0.7);
         return std::vector<std::string>{"info", (d / "txt").string()};
       },
       {"images.txt:"}},
      {"model names an image that does not exist",
       "info",
       [](const fs::path& d) {
         fs::remove(d / "scene/images/v1.png");
         return std::vector<std::string>{"info", (d / "scene").string()};
       },
       {"sparse/0", "v1.png", "is not in"}},
      {"images of different sizes",
       "train",
       [](const fs::path& d) {
         io::Image im;
         im.width = 20;
         im.height = 10;
         im.data.assign(20 * 10 * 3, 0.5f);
         io::write_image(d / "scene/images/v2.png", im);
         return train_on(d / "scene", d / "out");
       },
       {"v2.png", "20x10"}},
      {"corrupt PNG (valid header, garbage data)",
       "train",
       [](const fs::path& d) {
         std::string s = read_text(d / "scene/images/v0.png");
         for (size_t i = 40; i < s.size(); ++i) s[i] = static_cast<char>(i * 37);
         write_text(d / "scene/images/v0.png", s);
         return train_on(d / "scene", d / "out");
       },
       {"v0.png", "byte offset 33", "corrupt PNG"}},
      {"image of the model that is not an image at all",
       "train",
       [](const fs::path& d) {
         write_text(d / "scene/images/v1.png", "this is not a png");
         return train_on(d / "scene", d / "out");
       },
       {"v1.png", "decode"}},
      {"corrupt JPEG (not a JPEG at all)",
       "info",
       [](const fs::path& d) {
         write_text(d / "scene/images/v3.jpg", "this is not a jpeg");
         return std::vector<std::string>{"info", (d / "scene").string()};
       },
       {"v3.jpg", "decode"}},
      {"truncated JPEG (header only)",
       "info",
       [](const fs::path& d) {
         write_text(d / "scene/images/v3.jpg", std::string("\xFF\xD8\xFF\xE0\x00\x10JFIF", 10));
         return std::vector<std::string>{"info", (d / "scene").string()};
       },
       {"v3.jpg", "JPEG"}},
      {"events out of order",
       "info",
       [](const fs::path& d) {
         write_text(d / "ev.txt", "0.001 1 1 1\n0.003 2 2 -1\n0.002 3 3 1\n");
         return std::vector<std::string>{"info", (d / "ev.txt").string()};
       },
       {"ev.txt", "event 2", "time-sorted"}},
      {"events outside the sensor",
       "info",
       [](const fs::path& d) {
         write_text(d / "ev.txt", "# sensor 8 6\n0.000 1 1 1\n0.001 9 2 -1\n");
         return std::vector<std::string>{"info", (d / "ev.txt").string()};
       },
       {"ev.txt", "event 1", "outside the sensor"}},
      {"polarity not +-1 in events.txt",
       "info",
       [](const fs::path& d) {
         write_text(d / "ev.txt", "0.001 1 1 1\n0.002 2 2 7\n");
         return std::vector<std::string>{"info", (d / "ev.txt").string()};
       },
       {"ev.txt", "polarity"}},
      {"edi on a scene without events",
       "edi",
       [](const fs::path& d) {
         return std::vector<std::string>{"edi", (d / "scene").string(), "--out", (d / "edi").string()};
       },
       {"scene", "events"}},
      {"NaN in a PLY",
       "info",
       [](const fs::path& d) {
         write_text(d / "nan.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                    "property float f_dc_0\nproperty float f_dc_1\nproperty float f_dc_2\nproperty float opacity\n"
                    "property float scale_0\nproperty float scale_1\nproperty float scale_2\nproperty float rot_0\n"
                    "property float rot_1\nproperty float rot_2\nproperty float rot_3\nend_header\n"
                    "0 nan 0 0 0 0 0 -2 -2 -2 1 0 0 0\n");
         return std::vector<std::string>{"info", (d / "nan.ply").string()};
       },
       {"nan.ply"}},
      {"NaN in a binary PLY",
       "info",
       [](const fs::path& d) {
         render::Gaussians g;
         g.resize(2);
         g.set_zero();
         g.quats[0] = g.quats[4] = 1;
         g.means[4] = std::numeric_limits<float>::quiet_NaN();
         io::write_gaussian_ply(d / "nanb.ply", g);
         return std::vector<std::string>{"info", (d / "nanb.ply").string()};
       },
       {"nanb.ply"}},
      // A valid, empty file: `info` summarises it (count 0) and succeeds.
      {"PLY with zero Gaussians (valid, empty)",
       "info",
       [](const fs::path& d) {
         write_text(d / "zero.ply",
                    "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                    "property float z\nproperty float f_dc_0\nproperty float f_dc_1\nproperty float f_dc_2\n"
                    "property float opacity\nproperty float scale_0\nproperty float scale_1\nproperty float scale_2\n"
                    "property float rot_0\nproperty float rot_1\nproperty float rot_2\nproperty float rot_3\n"
                    "end_header\n");
         return std::vector<std::string>{"info", (d / "zero.ply").string()};
       },
       {"\"count\": 0"},
       0},
      {"wrong-size poses_bounds.npy",
       "info",
       [](const fs::path& d) {
         fs::remove_all(d / "scene/sparse");
         io::write_npy(d / "scene/poses_bounds.npy", {3, 5}, std::vector<double>(15, 1.0));
         return std::vector<std::string>{"info", (d / "scene").string()};
       },
       {"poses_bounds.npy", "got (3, 5)"}},
      {"truncated npy",
       "info",
       [](const fs::path& d) {
         fs::remove_all(d / "scene/sparse");
         io::write_npy(d / "scene/poses_bounds.npy", {3, 17}, std::vector<double>(51, 1.0));
         truncate_file(d / "scene/poses_bounds.npy", 0.5);
         return std::vector<std::string>{"info", (d / "scene").string()};
       },
       {"poses_bounds.npy", "bytes"}},
      {"NaN in a checkpoint",
       "train --resume",
       [](const fs::path& d) {
         auto a = train::read_checkpoint(d / "run/checkpoint.p3d");
         auto& v = a.f32.begin()->second;
         v.at(0) = std::numeric_limits<float>::quiet_NaN();
         train::write_checkpoint(d / "run/checkpoint.p3d", a);  // valid CRCs, bad value
         return std::vector<std::string>{"train", "--resume", (d / "run").string(), "--quiet"};
       },
       {"checkpoint.p3d", "not finite"}},
      {"truncated checkpoint",
       "eval",
       [](const fs::path& d) {
         truncate_file(d / "run/checkpoint.p3d", 0.7);
         return std::vector<std::string>{"eval", (d / "run").string()};
       },
       {"checkpoint.p3d"}},
      {"resume of a folder that is not a run",
       "train --resume",
       [](const fs::path& d) {
         return std::vector<std::string>{"train", "--resume", (d / "scene").string(), "--quiet"};
       },
       {"config.json"}},
      {"corrupt config.json in a run",
       "eval",
       [](const fs::path& d) {
         write_text(d / "run/config.json", "{\"iterations\": 4,, }");
         return std::vector<std::string>{"eval", (d / "run").string()};
       },
       {"config.json:1:"}},
      {"config.json with a wrong type",
       "train --resume",
       [](const fs::path& d) {
         write_text(d / "run/config.json", "{\"iterations\": \"many\"}");
         return std::vector<std::string>{"train", "--resume", (d / "run").string(), "--quiet"};
       },
       {"iterations"}},
      {"unwritable output folder (a file is in the way)",
       "train",
       [](const fs::path& d) {
         write_text(d / "blocker", "x");
         return train_on(d / "scene", d / "blocker" / "run");
       },
       {"blocker"}},
      {"init on a scene without images",
       "init",
       [](const fs::path& d) {
         fs::create_directories(d / "empty/images");
         return std::vector<std::string>{"init", (d / "empty").string(), "--out", (d / "sp").string()};
       },
       {"images"}},
  };
  return cases;
}

class BadInputTest : public ::testing::TestWithParam<size_t> {
 protected:
  static void SetUpTestSuite() {
    base_ = new Scratch();
    make_tiny_scene(*base_ / "scene", 4);
    if (const char* t = std::getenv("PRISM3D_BAD_INPUT_TABLE")) {
      table_.open(t);
      table_ << "| # | bad input | command | exit code | first line of the error |\n|---|---|---|---|---|\n";
    }
  }
  static void TearDownTestSuite() {
    table_.close();
    delete base_;
    base_ = nullptr;
  }
  static Scratch* base_;
  static std::ofstream table_;
};
Scratch* BadInputTest::base_ = nullptr;
std::ofstream BadInputTest::table_;

TEST_P(BadInputTest, ExitsWithCodeOneAndOneLineNamingTheFileAndTheProblem) {
  ASSERT_TRUE(fs::exists(prism3d_exe())) << prism3d_exe() << " is not built";
  const BadInput& c = bad_inputs().at(GetParam());
  SCOPED_TRACE(c.name);
  const fs::path d = *base_ / ("case" + std::to_string(GetParam()));
  fs::create_directories(d);
  fs::copy(*base_ / "scene", d / "scene", fs::copy_options::recursive);
  // The finished run is made once, on first use (ctest runs every case in its own process).
  if (std::string(c.command).rfind("train --resume", 0) == 0 || std::string(c.command) == "eval") {
    if (!fs::exists(*base_ / "run" / "metrics.json")) {
      const auto r = run_prism3d(train_on(*base_ / "scene", *base_ / "run"), *base_ / "run.log");
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
    fs::copy(*base_ / "run", d / "run", fs::copy_options::recursive);
  }
  const auto args = c.setup(d);
  const auto r = run_prism3d(args, d / "out.log");
  std::string first = r.output.substr(0, r.output.find('\n'));
  // The CLI prefixes "prism3d CMD: error: "; the table shows what follows, relative to the case dir.
  std::string shown = first;
  for (size_t at; (at = shown.find(d.string() + "/")) != std::string::npos;) shown.erase(at, d.string().size() + 1);
  for (size_t at; (at = shown.find('|')) != std::string::npos;) shown.replace(at, 1, "\\|");
  if (table_.is_open())
    table_ << "| " << GetParam() + 1 << " | " << c.name << " | `" << c.command << "` | "
           << (r.signal ? "signal " + std::to_string(r.signal) : std::to_string(r.exit_code)) << " | `" << shown
           << "` |\n";
  EXPECT_EQ(r.signal, 0) << "crashed: " << r.output;
  EXPECT_EQ(r.exit_code, c.exit_code) << r.output;
  if (c.exit_code == 0) {  // a valid input among the bad ones: its output holds the fragments
    for (const auto& f : c.fragments)
      EXPECT_NE(r.output.find(f), std::string::npos) << "'" << f << "' not in: " << r.output;
    return;
  }
  EXPECT_NE(first.find("error"), std::string::npos) << "first line: " << first;
  for (const auto& f : c.fragments) EXPECT_NE(first.find(f), std::string::npos) << "'" << f << "' not in: " << first;
  EXPECT_LE(r.output.size(), first.size() + 1) << "more than one line of output:\n" << r.output;
}

INSTANTIATE_TEST_SUITE_P(Table, BadInputTest, ::testing::Range<size_t>(0, bad_inputs().size()));

}  // namespace
}  // namespace prism3d::reliability
