// TEMPORARY measurement (not kept): builtin vs COLMAP over blur levels.
#include <gtest/gtest.h>
#include <cstdio>
#include <filesystem>
#include "core/common/error.hpp"
#include "core/eval/pose_error.hpp"
#include "core/math/so3.hpp"
#include "core/sfm/initialize.hpp"
#include "synthetic_room.hpp"
namespace prism3d::sfm {
TEST(Measure, BlurLevels) {
  namespace fs = std::filesystem;
  test::SyntheticRoom room;
  const int n = 10, W = 320, H = 240;
  const double f = 340;
  const auto views = test::sweep_views(n);
  for (double shift : {0.0, 0.25, 0.5, 0.8}) {
    const fs::path scene = fs::temp_directory_path() / ("prism3d_measure_" + std::to_string(int(shift * 100)));
    fs::remove_all(scene);
    std::vector<std::string> names;
    for (int k = 0; k < n; ++k) {
      char nm[32];
      std::snprintf(nm, sizeof nm, "%03d.png", k);
      names.push_back(nm);
      auto exp = shift > 0 ? test::blurred_exposure(views[k], shift, 9) : std::vector<test::PinholeView>{views[k]};
      io::write_image(scene / "images" / nm, room.render(exp, W, H, f, 2));
    }
    for (auto m : {InitMethod::kBuiltin, InitMethod::kColmap}) {
      InitOptions o;
      o.method = m;
      o.quiet = true;
      try {
        const InitResult r = initialize(scene, o);
        std::vector<Eigen::Matrix4d> est, gt;
        for (const auto& [id, img] : r.model.images) {
          const int k = std::find(names.begin(), names.end(), img.name) - names.begin();
          Eigen::Matrix4d a = Eigen::Matrix4d::Identity(), b = a;
          const Eigen::Matrix3d R = math::quaternion_to_rotation<double>(img.qvec);
          a.topLeftCorner<3, 3>() = R.transpose();
          a.topRightCorner<3, 1>() = -R.transpose() * img.tvec;
          b.topLeftCorner<3, 3>() = views[k].R.transpose();
          b.topRightCorner<3, 1>() = views[k].centre();
          est.push_back(a);
          gt.push_back(b);
        }
        double rel = NAN;
        if (est.size() >= 3) rel = eval::compute_ape(est, gt).relative_rmse;
        std::printf("MEASURE shift %.2f blur~%.0fpx %s: %d/%d registered, %zu points, rel APE %.4f, reproj %.3f px, f %.1f (true %.0f), %.1f s\n",
                    shift, f * shift * 0.7 / 5, r.stats.method.c_str(), r.stats.registered_images, n, r.stats.points, rel,
                    r.stats.mean_reprojection_error_px, r.stats.focal_px, f, r.stats.seconds);
      } catch (const std::exception& e) {
        std::printf("MEASURE shift %.2f %s: FAILED: %.200s\n", shift, m == InitMethod::kBuiltin ? "builtin" : "colmap", e.what());
      }
    }
  }
}
}  // namespace prism3d::sfm
