#include "core/io/tum.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/common/error.hpp"

namespace prism3d::io {
namespace {
namespace fs = std::filesystem;

fs::path write(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(PRISM3D_BINARY_DIR) / "io_tum_test";
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

std::string error_of(const fs::path& p) {
  try {
    read_tum(p);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Tum, LinesRoundTripWithSections) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  std::string text = "# header\n";
  std::vector<Eigen::Matrix4d> poses;
  for (int k = 0; k < 6; ++k) {
    if (k % 3 == 0) text += "# " + std::to_string(k / 3) + " img_" + std::to_string(k / 3) + ".png\n";
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.block<3, 3>(0, 0) = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
    T.block<3, 1>(0, 3) = Eigen::Vector3d(n(rng), n(rng), n(rng)) * 3.0;
    poses.push_back(T);
    text += tum_line(k / 3 + (k % 3) * 0.5, T);
  }
  const TumFile f = read_tum(write("good.tum", text + "\n  \n"));
  ASSERT_EQ(f.poses.size(), 6u);
  ASSERT_EQ(f.section_names.size(), 2u);
  EXPECT_EQ(f.section_names.at(1), "img_1.png");
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(f.poses[k].section, k / 3);
    EXPECT_NEAR(f.poses[k].t, k / 3 + (k % 3) * 0.5, 1e-9);
    EXPECT_LT((f.poses[k].T_wc - poses[k]).cwiseAbs().maxCoeff(), 2e-8) << k;
  }
}

TEST(Tum, BadLinesNameFileAndLine) {
  EXPECT_NE(error_of(write("short.tum", "0 0 0 0 0 0 0 1\n1 2 3\n")).find("short.tum:2"), std::string::npos);
  EXPECT_NE(error_of(write("nan.tum", "# c\n0 nan 0 0 0 0 0 1\n")).find("nan.tum:2"), std::string::npos);
  const std::string q = error_of(write("quat.tum", "0 0 0 0 0 0 0 2\n"));
  EXPECT_NE(q.find("quat.tum:1"), std::string::npos) << q;
  EXPECT_NE(q.find("unit"), std::string::npos) << q;
  EXPECT_NE(error_of(fs::path(PRISM3D_BINARY_DIR) / "no_such.tum").find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace prism3d::io
