#include "core/io/tum.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/common/error.hpp"

namespace prism3d::io {

std::string tum_line(double t, const Eigen::Matrix4d& T_wc) {
  const Eigen::Quaterniond q(Eigen::Matrix3d(T_wc.block<3, 3>(0, 0)));
  char line[256];
  std::snprintf(line, sizeof line, "%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", t, T_wc(0, 3), T_wc(1, 3), T_wc(2, 3),
                q.x(), q.y(), q.z(), q.w());
  return line;
}

TumFile read_tum(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw Error(path.string() + ": cannot open the TUM trajectory");
  TumFile out;
  int section = -1;
  std::string line;
  for (int no = 1; std::getline(in, line); ++no) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    if (line[first] == '#') {
      std::istringstream hs(line.substr(first + 1));
      int k;
      std::string name;
      if (hs >> k >> name) section = k, out.section_names[k] = name;
      continue;
    }
    std::istringstream ss(line);
    double v[8];
    for (double& x : v)
      if (!(ss >> x) || !std::isfinite(x))
        throw Error(path.string() + ":" + std::to_string(no) +
                    ": expected `t tx ty tz qx qy qz qw` (8 finite numbers)");
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3)
      throw Error(path.string() + ":" + std::to_string(no) + ": the quaternion is not unit length (norm " +
                  std::to_string(q.norm()) + ")");
    TumPose p;
    p.t = v[0];
    p.T_wc.block<3, 3>(0, 0) = q.normalized().toRotationMatrix();
    p.T_wc.block<3, 1>(0, 3) = Eigen::Vector3d(v[1], v[2], v[3]);
    p.section = section;
    out.poses.push_back(p);
  }
  return out;
}

}  // namespace prism3d::io
