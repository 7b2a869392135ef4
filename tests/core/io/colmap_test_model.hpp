#pragma once
// A small COLMAP model that uses every camera model, with observations and tracks, and its
// field-by-field comparison.
#include <gtest/gtest.h>

#include <cmath>

#include "core/io/colmap_model.hpp"

namespace prism3d::io::test {

inline ColmapModel make_test_model(bool all_models = true) {
  ColmapModel m;
  const int n_cams = all_models ? static_cast<int>(math::kCameraModels.size()) : 2;
  for (int c = 0; c < n_cams; ++c) {
    math::CameraIntrinsics cam;
    cam.camera_id = static_cast<std::uint32_t>(c + 1);
    cam.model = all_models ? math::kCameraModels[c].model
                           : (c == 0 ? math::CameraModel::kPinhole : math::CameraModel::kSimpleRadial);
    cam.width = 64 + c;
    cam.height = 48 + c;
    const int np = math::camera_model_info(cam.model).num_params;
    for (int k = 0; k < np; ++k)
      cam.params.push_back(k < 2 ? 50.0 + c + 0.1234567890123 * k : (k < 4 ? 24.5 + k : 0.001 * (k + 1) / 3.0));
    m.cameras[cam.camera_id] = cam;
  }
  const int n_images = 4;
  for (int i = 0; i < n_images; ++i) {
    ColmapImage im;
    im.image_id = static_cast<std::uint32_t>(10 + i);
    const double a = 0.1 * (i + 1);
    im.qvec = Eigen::Vector4d(std::cos(a), std::sin(a) / std::sqrt(3.0), std::sin(a) / std::sqrt(3.0),
                              std::sin(a) / std::sqrt(3.0));
    im.tvec = Eigen::Vector3d(0.1 * i, -0.2 / 3.0, 1.0 + i / 7.0);
    im.camera_id = static_cast<std::uint32_t>(1 + i % n_cams);
    im.name = "img_" + std::to_string(i) + ".png";
    for (int k = 0; k < 5; ++k) {
      im.xys.emplace_back(3.25 + k * 7.1 + i, 5.5 + k * 3.3);
      im.point3d_ids.push_back(k < 3 ? 100 + k : kInvalidPoint3DId);
    }
    m.images[im.image_id] = std::move(im);
  }
  for (int p = 0; p < 3; ++p) {
    ColmapPoint3D pt;
    pt.point3d_id = static_cast<std::uint64_t>(100 + p);
    pt.xyz = Eigen::Vector3d(p / 3.0, -p * 0.7, 4.0 + p);
    pt.rgb = {static_cast<std::uint8_t>(10 * p), 200, static_cast<std::uint8_t>(255 - p)};
    pt.error = 0.5 + p / 9.0;
    for (int i = 0; i < n_images; ++i)
      pt.track.push_back({static_cast<std::uint32_t>(10 + i), static_cast<std::uint32_t>(p)});
    m.points[pt.point3d_id] = std::move(pt);
  }
  return m;
}

// tol = 0: exact. Quaternions are compared up to sign.
inline void expect_models_equal(const ColmapModel& a, const ColmapModel& b, double tol = 0) {
  auto near = [&](double x, double y) { return std::abs(x - y) <= tol * std::max(1.0, std::abs(x)); };
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  for (const auto& [id, ca] : a.cameras) {
    ASSERT_TRUE(b.cameras.count(id)) << "camera " << id;
    const auto& cb = b.cameras.at(id);
    EXPECT_EQ(ca.model, cb.model) << "camera " << id;
    EXPECT_EQ(ca.width, cb.width);
    EXPECT_EQ(ca.height, cb.height);
    ASSERT_EQ(ca.params.size(), cb.params.size());
    for (size_t k = 0; k < ca.params.size(); ++k)
      EXPECT_TRUE(near(ca.params[k], cb.params[k]))
          << "camera " << id << " param " << k << ": " << ca.params[k] << " vs " << cb.params[k];
  }
  ASSERT_EQ(a.images.size(), b.images.size());
  for (const auto& [id, ia] : a.images) {
    ASSERT_TRUE(b.images.count(id)) << "image " << id;
    const auto& ib = b.images.at(id);
    EXPECT_EQ(ia.name, ib.name);
    EXPECT_EQ(ia.camera_id, ib.camera_id);
    const double sign = ia.qvec.dot(ib.qvec) < 0 ? -1 : 1;
    for (int k = 0; k < 4; ++k) EXPECT_TRUE(near(ia.qvec[k], sign * ib.qvec[k])) << "image " << id << " q" << k;
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(near(ia.tvec[k], ib.tvec[k])) << "image " << id << " t" << k;
    ASSERT_EQ(ia.xys.size(), ib.xys.size());
    for (size_t k = 0; k < ia.xys.size(); ++k) {
      EXPECT_TRUE(near(ia.xys[k].x(), ib.xys[k].x()) && near(ia.xys[k].y(), ib.xys[k].y()))
          << "image " << id << " point2D " << k;
      EXPECT_EQ(ia.point3d_ids[k], ib.point3d_ids[k]);
    }
  }
  ASSERT_EQ(a.points.size(), b.points.size());
  for (const auto& [id, pa] : a.points) {
    ASSERT_TRUE(b.points.count(id)) << "point " << id;
    const auto& pb = b.points.at(id);
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(near(pa.xyz[k], pb.xyz[k])) << "point " << id;
    EXPECT_EQ(pa.rgb, pb.rgb);
    EXPECT_TRUE(near(pa.error, pb.error)) << "point " << id << " error " << pa.error << " vs " << pb.error;
    ASSERT_EQ(pa.track.size(), pb.track.size());
    for (size_t k = 0; k < pa.track.size(); ++k) {
      EXPECT_EQ(pa.track[k].image_id, pb.track[k].image_id);
      EXPECT_EQ(pa.track[k].point2d_idx, pb.track[k].point2d_idx);
    }
  }
}

}  // namespace prism3d::io::test
