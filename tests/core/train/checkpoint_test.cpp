#include "core/train/checkpoint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/common/error.hpp"

namespace fs = std::filesystem;
using prism3d::train::CheckpointArchive;

namespace {

fs::path tmp_file(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("prism3d_ckpt_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

CheckpointArchive sample() {
  CheckpointArchive a;
  a.f32["gaussians/means"] = {1.f, 2.f, 3.f};
  a.f64["traj/0/params"] = {1e-5, -2e-5};
  a.i64["state"] = {42, 0};
  a.bytes["rng"] = "state text";
  return a;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

void spit(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
}

TEST(Checkpoint, RoundTrips) {
  auto p = tmp_file("a.p3d");
  prism3d::train::write_checkpoint(p, sample());
  auto b = prism3d::train::read_checkpoint(p);
  EXPECT_EQ(b.get_f32("gaussians/means"), sample().f32["gaussians/means"]);
  EXPECT_EQ(b.get_f64("traj/0/params"), sample().f64["traj/0/params"]);
  EXPECT_EQ(b.get_i64("state"), sample().i64["state"]);
  EXPECT_EQ(b.get_bytes("rng"), "state text");
  EXPECT_THROW(b.get_f32("missing"), prism3d::Error);
}

TEST(Checkpoint, RejectsTruncatedCorruptAndForeignFiles) {
  auto p = tmp_file("b.p3d");
  prism3d::train::write_checkpoint(p, sample());
  const std::string good = slurp(p);
  for (size_t cut : {size_t{0}, size_t{5}, size_t{20}, good.size() / 2, good.size() - 1}) {
    spit(p, good.substr(0, cut));
    try {
      prism3d::train::read_checkpoint(p);
      FAIL() << "truncated at " << cut << " was accepted";
    } catch (const prism3d::Error& e) {
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
  }
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x40;
  spit(p, flipped);
  EXPECT_THROW(prism3d::train::read_checkpoint(p), prism3d::Error);
  spit(p, "ply\nformat binary_little_endian 1.0\n");
  EXPECT_THROW(prism3d::train::read_checkpoint(p), prism3d::Error);
  EXPECT_THROW(prism3d::train::read_checkpoint(tmp_file("does_not_exist.p3d")), prism3d::Error);
}

TEST(Checkpoint, RejectsNaN) {
  auto p = tmp_file("c.p3d");
  auto a = sample();
  a.f32["gaussians/means"][1] = std::nanf("");
  prism3d::train::write_checkpoint(p, a);
  try {
    prism3d::train::read_checkpoint(p);
    FAIL() << "NaN accepted";
  } catch (const prism3d::Error& e) {
    EXPECT_NE(std::string(e.what()).find("gaussians/means"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("element 1"), std::string::npos) << e.what();
  }
}

TEST(Checkpoint, FailedWriteKeepsThePreviousFile) {
  auto p = tmp_file("d.p3d");
  prism3d::train::write_checkpoint(p, sample());
  const std::string before = slurp(p);
  // A target whose parent is a regular file cannot be written, even as root.
  EXPECT_THROW(prism3d::train::write_checkpoint(p / "child.p3d", sample()), prism3d::Error);
  EXPECT_EQ(slurp(p), before);
}

}  // namespace
