#include "core/io/llff.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "core/common/error.hpp"
#include "core/io/npy.hpp"

namespace prism3d::io {
namespace fs = std::filesystem;

LlffPoses read_llff_poses(const fs::path& scene_dir, const std::vector<std::string>& image_names, int width,
                          int height) {
  const fs::path pb_path = scene_dir / "poses_bounds.npy";
  const fs::path k_path = scene_dir / "hwf_cxcy.npy";
  const std::string file = pb_path.string();
  const NpyArray pb = read_npy(pb_path);
  std::error_code ec;
  const bool have_k = fs::is_regular_file(k_path, ec);
  // With hwf_cxcy.npy the rows hold 3x4 poses (12) + bounds (2); otherwise 3x5 (15) + 2.
  if (pb.shape.size() != 2 || (pb.shape[1] != 17 && pb.shape[1] != 14)) {
    std::string got = "(";
    for (size_t i = 0; i < pb.shape.size(); ++i) got += (i ? ", " : "") + std::to_string(pb.shape[i]);
    throw Error(file + ": expected shape (N, 17) or (N, 14), got " + got + ")");
  }
  const size_t cols = pb.shape[1];
  const size_t n = pb.shape[0];
  if (cols == 14 && !have_k) throw Error(file + ": 14 columns need hwf_cxcy.npy next to it, which is missing");
  if (n != image_names.size())
    throw Error(file + ": " + std::to_string(n) + " poses but images/ holds " + std::to_string(image_names.size()) +
                " images");
  for (size_t i = 0; i < pb.data.size(); ++i)
    if (!std::isfinite(pb.data[i])) throw Error(file + ": row " + std::to_string(i / cols) + ": non-finite value");
  if (width <= 0 || height <= 0) throw Error(file + ": image size unknown");

  double fx = 0, fy = 0, cx = 0, cy = 0;
  if (have_k) {
    const NpyArray k = read_npy(k_path);
    if (k.size() != 6)
      throw Error(k_path.string() + ": expected 6 values (h, w, fx, fy, cx, cy), got " + std::to_string(k.size()));
    for (double v : k.data)
      if (!std::isfinite(v)) throw Error(k_path.string() + ": non-finite value");
    if (k.data[0] <= 0 || k.data[1] <= 0) throw Error(k_path.string() + ": expected positive h and w");
    const double sx = width / k.data[1], sy = height / k.data[0];
    fx = k.data[2] * sx, fy = k.data[3] * sy, cx = k.data[4] * sx, cy = k.data[5] * sy;
  } else {
    const double h = pb.at(0, 4), w = pb.at(0, 9), f = pb.at(0, 14);
    if (h <= 0 || w <= 0 || f <= 0) throw Error(file + ": row 0: expected positive H, W, focal in the 5th column");
    // Images may be a downsampled copy of the resolution the poses were estimated at.
    fx = f * width / w, fy = f * height / h, cx = width / 2.0, cy = height / 2.0;
  }

  LlffPoses out;
  math::CameraIntrinsics cam;
  cam.camera_id = 1;
  cam.model = math::CameraModel::kPinhole;
  cam.width = static_cast<std::uint64_t>(width);
  cam.height = static_cast<std::uint64_t>(height);
  cam.params = {fx, fy, cx, cy};
  out.model.cameras[1] = cam;
  const size_t pose_cols = cols == 17 ? 5 : 4;
  for (size_t i = 0; i < n; ++i) {
    Eigen::Matrix3d r_llff;
    Eigen::Vector3d t;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) r_llff(r, c) = pb.at(i, r * pose_cols + c);
      t[r] = pb.at(i, r * pose_cols + 3);
    }
    // LLFF columns (down, right, back) -> OpenCV (right, down, forward).
    Eigen::Matrix3d r_cv;
    r_cv.col(0) = r_llff.col(1);
    r_cv.col(1) = r_llff.col(0);
    r_cv.col(2) = -r_llff.col(2);
    const double ortho = (r_cv.transpose() * r_cv - Eigen::Matrix3d::Identity()).norm();
    if (ortho > 1e-3 || r_cv.determinant() < 0)
      throw Error(file + ": row " + std::to_string(i) +
                  ": the 3x3 part is not a rotation (|RᵀR − I| = " + std::to_string(ortho) + ")");
    // Re-orthonormalise (float32 exports carry ~1e-7 error) before the quaternion.
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(r_cv, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix3d r_c2w = svd.matrixU() * svd.matrixV().transpose();
    const Eigen::Matrix3d r_w2c = r_c2w.transpose();
    const Eigen::Quaterniond q(r_w2c);
    ColmapImage im;
    im.image_id = static_cast<std::uint32_t>(i + 1);
    im.camera_id = 1;
    im.name = image_names[i];
    im.qvec = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
    im.tvec = -r_w2c * t;
    out.model.images[im.image_id] = std::move(im);
    out.bounds.emplace_back(pb.at(i, cols - 2), pb.at(i, cols - 1));
  }
  return out;
}

void write_llff_poses(const fs::path& scene_dir, const ColmapModel& model, const std::vector<std::string>& image_names,
                      const std::vector<std::pair<double, double>>& bounds) {
  const fs::path path = scene_dir / "poses_bounds.npy";
  auto cam_it = model.cameras.find(1);
  if (cam_it == model.cameras.end() || cam_it->second.params.empty())
    throw Error(path.string() + ": cannot write LLFF poses: the model has no camera 1");
  const auto& cam = cam_it->second;
  if (bounds.size() != image_names.size())
    throw Error(path.string() + ": cannot write LLFF poses: bounds size mismatch");
  std::vector<double> data;
  for (size_t i = 0; i < image_names.size(); ++i) {
    const ColmapImage* im = find_image_by_name(model, image_names[i]);
    if (!im) throw Error(path.string() + ": cannot write LLFF poses: no image '" + image_names[i] + "' in the model");
    const Eigen::Quaterniond q(im->qvec[0], im->qvec[1], im->qvec[2], im->qvec[3]);
    const Eigen::Matrix3d r_c2w = q.normalized().toRotationMatrix().transpose();
    const Eigen::Vector3d c = -r_c2w * im->tvec;
    Eigen::Matrix3d r_llff;
    r_llff.col(0) = r_c2w.col(1);
    r_llff.col(1) = r_c2w.col(0);
    r_llff.col(2) = -r_c2w.col(2);
    const double hwf[3] = {double(cam.height), double(cam.width), cam.params[0]};
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) data.push_back(r_llff(r, k));
      data.push_back(c[r]);
      data.push_back(hwf[r]);
    }
    data.push_back(bounds[i].first);
    data.push_back(bounds[i].second);
  }
  write_npy(path, {image_names.size(), 17}, data);
}

}  // namespace prism3d::io
