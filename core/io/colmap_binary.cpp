// COLMAP binary model files (docs/formats.md#colmap-models): cameras.bin, images.bin, points3D.bin.
#include <cstring>

#include "core/io/atomic_file.hpp"
#include "core/io/byte_reader.hpp"
#include "core/io/colmap_detail.hpp"

namespace prism3d::io {
namespace fs = std::filesystem;

namespace {

// Smallest encodings, used to bound counts before allocating.
constexpr size_t kMinCameraBytes = 4 + 4 + 8 + 8 + 3 * 8;
constexpr size_t kMinImageBytes = 4 + 7 * 8 + 4 + 1 + 8;
constexpr size_t kPoint2DBytes = 8 + 8 + 8;
constexpr size_t kMinPointBytes = 8 + 3 * 8 + 3 + 8 + 8;
constexpr size_t kTrackElementBytes = 4 + 4;

void read_cameras(const fs::path& path, ColmapModel& m) {
  const MappedFile bytes(path);
  ByteReader r(bytes.view(), path.string());
  const size_t count_at = r.offset();
  const auto n = r.read<std::uint64_t>("number of cameras (uint64)");
  r.check_count(n, kMinCameraBytes, count_at, "cameras");
  for (std::uint64_t i = 0; i < n; ++i) {
    const size_t at = r.offset();
    auto fail = [&](const std::string& w) { r.fail_at(at, w); };
    math::CameraIntrinsics cam;
    cam.camera_id = r.read<std::uint32_t>("camera_id (uint32)");
    const size_t model_at = r.offset();
    const auto model_id = r.read<std::int32_t>("model_id (int32)");
    const auto info = math::camera_model_by_id(model_id);
    if (!info)
      r.fail_at(model_at, "unknown camera model id " + std::to_string(model_id) + " (expected 0.." +
                              std::to_string(math::kCameraModels.size() - 1) + ")");
    cam.model = info->model;
    cam.width = r.read<std::uint64_t>("width (uint64)");
    cam.height = r.read<std::uint64_t>("height (uint64)");
    r.require(info->num_params * sizeof(double), std::string(info->name) + " parameters");
    cam.params.resize(info->num_params);
    for (auto& p : cam.params) p = r.read_finite_double("camera parameter");
    detail::check_camera_params(cam, fail);
    if (!m.cameras.emplace(cam.camera_id, cam).second) fail("duplicate camera_id " + std::to_string(cam.camera_id));
  }
  if (!r.at_end())
    r.fail("expected end of file after " + std::to_string(n) + " cameras, found " + std::to_string(r.remaining()) +
           " more bytes");
}

void read_images(const fs::path& path, ColmapModel& m) {
  const MappedFile bytes(path);
  ByteReader r(bytes.view(), path.string());
  const size_t count_at = r.offset();
  const auto n = r.read<std::uint64_t>("number of images (uint64)");
  r.check_count(n, kMinImageBytes, count_at, "images");
  for (std::uint64_t i = 0; i < n; ++i) {
    const size_t at = r.offset();
    auto fail = [&](const std::string& w) { r.fail_at(at, w); };
    ColmapImage im;
    im.image_id = r.read<std::uint32_t>("image_id (uint32)");
    for (int k = 0; k < 4; ++k) im.qvec[k] = r.read_finite_double("qvec");
    for (int k = 0; k < 3; ++k) im.tvec[k] = r.read_finite_double("tvec");
    im.camera_id = r.read<std::uint32_t>("camera_id (uint32)");
    im.name = r.read_cstring("image name");
    const size_t np_at = r.offset();
    const auto np = r.read<std::uint64_t>("number of points2D (uint64)");
    r.check_count(np, kPoint2DBytes, np_at, "points2D");
    im.xys.resize(np);
    im.point3d_ids.resize(np);
    for (std::uint64_t k = 0; k < np; ++k) {
      im.xys[k].x() = r.read_finite_double("point2D x");
      im.xys[k].y() = r.read_finite_double("point2D y");
      const size_t id_at = r.offset();
      im.point3d_ids[k] = r.read<std::int64_t>("point3D_id (int64)");
      if (im.point3d_ids[k] < kInvalidPoint3DId)
        r.fail_at(id_at, "expected point3D_id >= 0 or -1, got " + std::to_string(im.point3d_ids[k]));
    }
    detail::check_image_pose(im, m, fail);
    const auto id = im.image_id;
    if (!m.images.emplace(id, std::move(im)).second) fail("duplicate image_id " + std::to_string(id));
  }
  if (!r.at_end())
    r.fail("expected end of file after " + std::to_string(n) + " images, found " + std::to_string(r.remaining()) +
           " more bytes");
}

void read_points(const fs::path& path, ColmapModel& m) {
  const MappedFile bytes(path);
  ByteReader r(bytes.view(), path.string());
  const size_t count_at = r.offset();
  const auto n = r.read<std::uint64_t>("number of points3D (uint64)");
  r.check_count(n, kMinPointBytes, count_at, "points3D");
  for (std::uint64_t i = 0; i < n; ++i) {
    const size_t at = r.offset();
    ColmapPoint3D p;
    p.point3d_id = r.read<std::uint64_t>("point3D_id (uint64)");
    for (int k = 0; k < 3; ++k) p.xyz[k] = r.read_finite_double("point xyz");
    for (int k = 0; k < 3; ++k) p.rgb[k] = r.read<std::uint8_t>("point rgb");
    p.error = r.read_finite_double("point error");
    const size_t nt_at = r.offset();
    const auto nt = r.read<std::uint64_t>("track length (uint64)");
    r.check_count(nt, kTrackElementBytes, nt_at, "track elements");
    p.track.resize(nt);
    for (auto& el : p.track) {
      const size_t el_at = r.offset();
      el.image_id = r.read<std::uint32_t>("track image_id (uint32)");
      el.point2d_idx = r.read<std::uint32_t>("track point2D_idx (uint32)");
      detail::check_track_element(el, p.point3d_id, m, [&](const std::string& w) { r.fail_at(el_at, w); });
    }
    const auto id = p.point3d_id;
    if (!m.points.emplace(id, std::move(p)).second) r.fail_at(at, "duplicate point3D_id " + std::to_string(id));
  }
  if (!r.at_end())
    r.fail("expected end of file after " + std::to_string(n) + " points3D, found " + std::to_string(r.remaining()) +
           " more bytes");
}

template <class T>
void put(std::string& out, T v) {
  char buf[sizeof(T)];
  std::memcpy(buf, &v, sizeof(T));
  out.append(buf, sizeof(T));
}

}  // namespace

namespace detail {
ColmapModel read_colmap_binary(const fs::path& dir) {
  ColmapModel m;
  read_cameras(dir / "cameras.bin", m);
  read_images(dir / "images.bin", m);
  read_points(dir / "points3D.bin", m);
  return m;
}
}  // namespace detail

void write_colmap_model_binary(const ColmapModel& model, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw Error(dir.string() + ": cannot create model directory");

  std::string cams;
  put<std::uint64_t>(cams, model.cameras.size());
  for (const auto& [id, c] : model.cameras) {
    detail::check_camera_params(c, [&](const std::string& w) { throw Error(dir.string() + ": cannot write " + w); });
    put<std::uint32_t>(cams, id);
    put<std::int32_t>(cams, static_cast<int>(c.model));
    put<std::uint64_t>(cams, c.width);
    put<std::uint64_t>(cams, c.height);
    for (double p : c.params) put<double>(cams, p);
  }

  std::string ims;
  put<std::uint64_t>(ims, model.images.size());
  for (const auto& [id, im] : model.images) {
    if (im.xys.size() != im.point3d_ids.size())
      throw Error(dir.string() + ": cannot write image " + std::to_string(id) +
                  ": xys and point3d_ids differ in length");
    if (im.name.find('\0') != std::string::npos)
      throw Error(dir.string() + ": cannot write image " + std::to_string(id) + ": name contains NUL");
    put<std::uint32_t>(ims, id);
    for (int k = 0; k < 4; ++k) put<double>(ims, im.qvec[k]);
    for (int k = 0; k < 3; ++k) put<double>(ims, im.tvec[k]);
    put<std::uint32_t>(ims, im.camera_id);
    ims.append(im.name);
    ims.push_back('\0');
    put<std::uint64_t>(ims, im.xys.size());
    for (size_t k = 0; k < im.xys.size(); ++k) {
      put<double>(ims, im.xys[k].x());
      put<double>(ims, im.xys[k].y());
      put<std::int64_t>(ims, im.point3d_ids[k]);
    }
  }

  std::string pts;
  put<std::uint64_t>(pts, model.points.size());
  for (const auto& [id, p] : model.points) {
    put<std::uint64_t>(pts, id);
    for (int k = 0; k < 3; ++k) put<double>(pts, p.xyz[k]);
    for (int k = 0; k < 3; ++k) put<std::uint8_t>(pts, p.rgb[k]);
    put<double>(pts, p.error);
    put<std::uint64_t>(pts, p.track.size());
    for (const auto& el : p.track) {
      put<std::uint32_t>(pts, el.image_id);
      put<std::uint32_t>(pts, el.point2d_idx);
    }
  }
  write_file_atomic(dir / "cameras.bin", cams);
  write_file_atomic(dir / "images.bin", ims);
  write_file_atomic(dir / "points3D.bin", pts);
}

}  // namespace prism3d::io
