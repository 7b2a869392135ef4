// COLMAP text model files: cameras.txt, images.txt (two lines per image), points3D.txt.
#include <sstream>

#include "core/io/atomic_file.hpp"
#include "core/io/byte_reader.hpp"
#include "core/io/colmap_detail.hpp"

namespace prism3d::io {
namespace fs = std::filesystem;

namespace {

void read_cameras(const fs::path& path, ColmapModel& m) {
  const std::string text = read_file_bytes(path);
  TextReader r(text, path.string());
  auto fail = [&](const std::string& w) { r.fail(w); };
  std::string_view line;
  while (r.next_data_line(line)) {
    const auto tok = split_ws(line);
    if (tok.size() < 4) r.fail("expected 'CAMERA_ID MODEL WIDTH HEIGHT PARAMS...'");
    math::CameraIntrinsics cam;
    cam.camera_id = parse_token<std::uint32_t>(r, tok[0], "CAMERA_ID");
    const auto info = math::camera_model_by_name(tok[1]);
    if (!info) r.fail("unknown camera model '" + std::string(tok[1]) + "'");
    cam.model = info->model;
    cam.width = parse_token<std::uint64_t>(r, tok[2], "WIDTH");
    cam.height = parse_token<std::uint64_t>(r, tok[3], "HEIGHT");
    for (size_t k = 4; k < tok.size(); ++k) cam.params.push_back(parse_token<double>(r, tok[k], "camera parameter"));
    detail::check_camera_params(cam, fail);
    if (!m.cameras.emplace(cam.camera_id, cam).second) r.fail("duplicate camera_id " + std::to_string(cam.camera_id));
  }
}

void read_images(const fs::path& path, ColmapModel& m) {
  const std::string text = read_file_bytes(path);
  TextReader r(text, path.string());
  auto fail = [&](const std::string& w) { r.fail(w); };
  std::string_view line;
  while (r.next_data_line(line)) {
    const auto tok = split_ws(line);
    if (tok.size() != 10)
      r.fail("expected 'IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME' (10 fields, no spaces in NAME), got " +
             std::to_string(tok.size()) + " fields");
    ColmapImage im;
    im.image_id = parse_token<std::uint32_t>(r, tok[0], "IMAGE_ID");
    for (int k = 0; k < 4; ++k) im.qvec[k] = parse_token<double>(r, tok[1 + k], "quaternion component");
    for (int k = 0; k < 3; ++k) im.tvec[k] = parse_token<double>(r, tok[5 + k], "translation component");
    im.camera_id = parse_token<std::uint32_t>(r, tok[8], "CAMERA_ID");
    im.name = std::string(tok[9]);
    detail::check_image_pose(im, m, fail);
    if (m.images.count(im.image_id)) r.fail("duplicate image_id " + std::to_string(im.image_id));
    // The observation line follows directly and is empty for an image without points.
    std::string_view pts;
    if (r.next_line(pts)) {
      const auto pt = split_ws(pts);
      if (pt.size() % 3 != 0)
        r.fail("expected 'X Y POINT3D_ID' triples for image " + std::to_string(im.image_id) + ", got " +
               std::to_string(pt.size()) + " values");
      im.xys.reserve(pt.size() / 3);
      im.point3d_ids.reserve(pt.size() / 3);
      for (size_t k = 0; k < pt.size(); k += 3) {
        const double x = parse_token<double>(r, pt[k], "point2D X");
        const double y = parse_token<double>(r, pt[k + 1], "point2D Y");
        const auto id = parse_token<std::int64_t>(r, pt[k + 2], "POINT3D_ID");
        if (id < kInvalidPoint3DId) r.fail("expected POINT3D_ID >= 0 or -1, got " + std::to_string(id));
        im.xys.emplace_back(x, y);
        im.point3d_ids.push_back(id);
      }
    }
    const auto id = im.image_id;
    m.images.emplace(id, std::move(im));
  }
}

void read_points(const fs::path& path, ColmapModel& m) {
  const std::string text = read_file_bytes(path);
  TextReader r(text, path.string());
  auto fail = [&](const std::string& w) { r.fail(w); };
  std::string_view line;
  while (r.next_data_line(line)) {
    const auto tok = split_ws(line);
    if (tok.size() < 8 || (tok.size() - 8) % 2 != 0)
      r.fail("expected 'POINT3D_ID X Y Z R G B ERROR (IMAGE_ID POINT2D_IDX)...', got " + std::to_string(tok.size()) +
             " fields");
    ColmapPoint3D p;
    p.point3d_id = parse_token<std::uint64_t>(r, tok[0], "POINT3D_ID");
    for (int k = 0; k < 3; ++k) p.xyz[k] = parse_token<double>(r, tok[1 + k], "coordinate");
    for (int k = 0; k < 3; ++k) {
      const auto c = parse_token<unsigned>(r, tok[4 + k], "colour");
      if (c > 255) r.fail("expected a colour in 0..255, got " + std::to_string(c));
      p.rgb[k] = static_cast<std::uint8_t>(c);
    }
    p.error = parse_token<double>(r, tok[7], "ERROR");
    p.track.resize((tok.size() - 8) / 2);
    for (size_t k = 0; k < p.track.size(); ++k) {
      p.track[k].image_id = parse_token<std::uint32_t>(r, tok[8 + 2 * k], "track IMAGE_ID");
      p.track[k].point2d_idx = parse_token<std::uint32_t>(r, tok[9 + 2 * k], "track POINT2D_IDX");
      detail::check_track_element(p.track[k], p.point3d_id, m, fail);
    }
    const auto id = p.point3d_id;
    if (!m.points.emplace(id, std::move(p)).second) r.fail("duplicate point3D_id " + std::to_string(id));
  }
}

}  // namespace

namespace detail {
ColmapModel read_colmap_text(const fs::path& dir) {
  ColmapModel m;
  read_cameras(dir / "cameras.txt", m);
  read_images(dir / "images.txt", m);
  read_points(dir / "points3D.txt", m);
  return m;
}
}  // namespace detail

void write_colmap_model_text(const ColmapModel& model, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw Error(dir.string() + ": cannot create model directory");
  auto d = [](double v) { return format_double(v); };

  std::ostringstream cams;
  cams << "# Camera list with one line of data per camera:\n"
       << "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
       << "# Number of cameras: " << model.cameras.size() << "\n";
  for (const auto& [id, c] : model.cameras) {
    detail::check_camera_params(c, [&](const std::string& w) { throw Error(dir.string() + ": cannot write " + w); });
    cams << id << ' ' << math::camera_model_info(c.model).name << ' ' << c.width << ' ' << c.height;
    for (double p : c.params) cams << ' ' << d(p);
    cams << '\n';
  }

  size_t n_obs = 0;
  for (const auto& [id, im] : model.images) n_obs += im.xys.size();
  std::ostringstream ims;
  ims << "# Image list with two lines of data per image:\n"
      << "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
      << "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
      << "# Number of images: " << model.images.size()
      << ", mean observations per image: " << (model.images.empty() ? 0.0 : double(n_obs) / model.images.size())
      << "\n";
  for (const auto& [id, im] : model.images) {
    if (im.name.empty() || im.name.find_first_of(" \t\r\n") != std::string::npos)
      throw Error(dir.string() + ": cannot write image " + std::to_string(id) + " to text: name '" + im.name +
                  "' is empty or contains whitespace");
    if (im.xys.size() != im.point3d_ids.size())
      throw Error(dir.string() + ": cannot write image " + std::to_string(id) +
                  ": xys and point3d_ids differ in length");
    ims << id;
    for (int k = 0; k < 4; ++k) ims << ' ' << d(im.qvec[k]);
    for (int k = 0; k < 3; ++k) ims << ' ' << d(im.tvec[k]);
    ims << ' ' << im.camera_id << ' ' << im.name << '\n';
    for (size_t k = 0; k < im.xys.size(); ++k) {
      if (k) ims << ' ';
      ims << d(im.xys[k].x()) << ' ' << d(im.xys[k].y()) << ' ' << im.point3d_ids[k];
    }
    ims << '\n';
  }

  size_t n_track = 0;
  for (const auto& [id, p] : model.points) n_track += p.track.size();
  std::ostringstream pts;
  pts << "# 3D point list with one line of data per point:\n"
      << "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
      << "# Number of points: " << model.points.size()
      << ", mean track length: " << (model.points.empty() ? 0.0 : double(n_track) / model.points.size()) << "\n";
  for (const auto& [id, p] : model.points) {
    pts << id << ' ' << d(p.xyz.x()) << ' ' << d(p.xyz.y()) << ' ' << d(p.xyz.z()) << ' ' << int(p.rgb[0]) << ' '
        << int(p.rgb[1]) << ' ' << int(p.rgb[2]) << ' ' << d(p.error);
    for (const auto& el : p.track) pts << ' ' << el.image_id << ' ' << el.point2d_idx;
    pts << '\n';
  }
  write_file_atomic(dir / "cameras.txt", cams.view());
  write_file_atomic(dir / "images.txt", ims.view());
  write_file_atomic(dir / "points3D.txt", pts.view());
}

}  // namespace prism3d::io
