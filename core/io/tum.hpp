#pragma once
// TUM trajectory text: `t tx ty tz qx qy qz qw` per line (camera-to-world), `#` comments. Runs
// write t = image index + u, so one file holds every exposure (see run_outputs.cpp).
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace prism3d::io {

struct TumPose {
  double t = 0;
  Eigen::Matrix4d T_wc = Eigen::Matrix4d::Identity();
  int section = -1;  // K of the latest `# K NAME` comment above this line (-1: none)
};

struct TumFile {
  std::vector<TumPose> poses;                // in file order
  std::map<int, std::string> section_names;  // `# K NAME` comments
};

// One line, newline included; 9 decimals (sub-micrometre at room scale).
std::string tum_line(double t, const Eigen::Matrix4d& T_wc);
// Throws prism3d::Error naming the file and line for anything that is not 8 finite numbers with
// a unit quaternion (within 1e-3; it is renormalised).
TumFile read_tum(const std::filesystem::path& path);

}  // namespace prism3d::io
