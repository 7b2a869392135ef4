// Reader of per-view blur path files.
#include "core/sfm/blur_paths_file.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "core/common/error.hpp"

namespace prism3d::sfm {
namespace {
// Displacements are image pixels: far beyond any image, and small enough that a path's centroid
// and the recentred points stay finite in float (a value past float's range used to become inf,
// and the recentring NaN).
constexpr double kMaxDisplacementPx = 1e6;
}  // namespace

std::vector<BlurPath> read_blur_paths(const std::filesystem::path& file, const std::vector<std::string>& names) {
  std::ifstream in(file);
  if (!in) throw Error(file.string() + ": cannot open the blur paths file");
  std::map<std::string, BlurPath> by_name;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto where = [&] { return file.string() + ":" + std::to_string(number) + ": "; };
    std::istringstream ss(line);
    std::string name;
    if (!(ss >> name) || name[0] == '#') continue;
    std::vector<double> v;
    std::string token;
    while (ss >> token) {
      size_t used = 0;
      double x = 0;
      try {
        x = std::stod(token, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != token.size() || !std::isfinite(x)) throw Error(where() + "'" + token + "' is not a finite number");
      if (std::abs(x) > kMaxDisplacementPx)
        throw Error(where() + "'" + token + "' is beyond +-1e6 px (displacements are image pixels)");
      v.push_back(x);
    }
    if (v.empty() || v.size() % 2)
      throw Error(where() + "expected NAME followed by pairs dx dy, got " + std::to_string(v.size()) + " numbers");
    BlurPath path;
    for (size_t i = 0; i < v.size(); i += 2) path.emplace_back(static_cast<float>(v[i]), static_cast<float>(v[i + 1]));
    if (!by_name.emplace(name, centred(std::move(path))).second) throw Error(where() + "a second path for " + name);
  }
  std::vector<BlurPath> out;
  for (const auto& n : names) {
    const auto it = by_name.find(n);
    if (it == by_name.end()) throw Error(file.string() + ": no blur path for image " + n);
    out.push_back(it->second);
  }
  return out;
}

}  // namespace prism3d::sfm
