// Writes the seed corpora of the fuzz targets from the project's own writers (no downloaded
// files): `fuzz_seeds OUT` fills OUT/<target>/ with valid inputs in each target's packing.
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "core/io/byte_reader.hpp"
#include "core/io/colmap_model.hpp"
#include "core/io/events.hpp"
#include "core/io/image.hpp"
#include "core/io/json.hpp"
#include "core/io/llff.hpp"
#include "core/io/npy.hpp"
#include "core/io/ply.hpp"
#include "core/io/tum.hpp"
#include "core/train/checkpoint.hpp"
#include "core/train/train_config.hpp"
#include "tests/fuzz/fuzz_util.hpp"

namespace fs = std::filesystem;
using namespace prism3d;

namespace {

std::string slurp(const fs::path& p) { return io::read_file_bytes(p); }
void put(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << bytes;
}
std::string join(std::initializer_list<std::string> parts) {
  std::string out;
  bool first = true;
  for (const auto& s : parts) {
    if (!first) out += prism3d::fuzz::kSplit;
    out += s;
    first = false;
  }
  return out;
}

io::ColmapModel make_model(int n_images) {
  io::ColmapModel m;
  math::CameraIntrinsics cam;
  cam.camera_id = 1;
  cam.model = math::CameraModel::kPinhole;
  cam.width = 8;
  cam.height = 6;
  cam.params = {7.5, 7.0, 4.0, 3.0};
  m.cameras[1] = cam;
  math::CameraIntrinsics cam2 = cam;
  cam2.camera_id = 2;
  cam2.model = math::CameraModel::kSimpleRadial;
  cam2.params = {7.5, 4.0, 3.0, 0.01};
  m.cameras[2] = cam2;
  for (int i = 0; i < n_images; ++i) {
    io::ColmapImage im;
    im.image_id = static_cast<std::uint32_t>(i + 1);
    const double a = 0.1 * (i + 1);
    im.qvec = Eigen::Vector4d(std::cos(a), std::sin(a), 0, 0);
    im.tvec = Eigen::Vector3d(0.1 * i, 0, 1);
    im.camera_id = 1 + (i % 2);
    im.name = std::string(1, char('a' + i)) + ".png";
    for (int k = 0; k < 3; ++k) {
      im.xys.emplace_back(1.5 + k, 2.25 + k);
      im.point3d_ids.push_back(k < 2 ? 1 + k : io::kInvalidPoint3DId);
    }
    m.images[im.image_id] = im;
  }
  for (int p = 0; p < 2; ++p) {
    io::ColmapPoint3D pt;
    pt.point3d_id = static_cast<std::uint64_t>(p + 1);
    pt.xyz = Eigen::Vector3d(0.1 * p, 0.2, 3);
    pt.rgb = {10, 20, 30};
    pt.error = 0.5;
    for (int i = 0; i < n_images; ++i)
      pt.track.push_back({static_cast<std::uint32_t>(i + 1), static_cast<std::uint32_t>(p)});
    m.points[pt.point3d_id] = pt;
  }
  return m;
}

render::Gaussians make_gaussians(int n) {
  render::Gaussians g;
  g.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) g.means[i * 3 + k] = 0.1f * i + k;
    g.quats[i * 4] = 1;
    for (int k = 0; k < 3; ++k) g.log_scales[i * 3 + k] = -2.0f;
    g.opacity_logits[i] = 0.3f * i;
    for (int k = 0; k < 3; ++k) g.sh0[i * 3 + k] = 0.1f * k;
    for (int k = 0; k < render::kShRestCoeffs * 3; ++k) g.sh_rest[i * render::kShRestCoeffs * 3 + k] = 0.01f * k;
  }
  return g;
}

io::EventStream make_events(int n, int w, int h) {
  io::EventStream ev;
  ev.width = w;
  ev.height = h;
  for (int i = 0; i < n; ++i) {
    ev.t.push_back(0.001 * i);
    ev.x.push_back(static_cast<std::uint16_t>(i % w));
    ev.y.push_back(static_cast<std::uint16_t>((i * 7) % h));
    ev.p.push_back(i % 3 ? 1 : -1);
  }
  return ev;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_seeds OUT\n";
    return 2;
  }
  const fs::path out = argv[1];
  const fs::path tmp = out / ".tmp";
  fs::create_directories(tmp);

  // COLMAP binary and text.
  for (int n : {1, 3}) {
    const auto m = make_model(n);
    io::write_colmap_model_binary(m, tmp / "bin");
    put(out / "colmap_binary" / ("model" + std::to_string(n)),
        join({slurp(tmp / "bin/cameras.bin"), slurp(tmp / "bin/images.bin"), slurp(tmp / "bin/points3D.bin")}));
    io::write_colmap_model_text(m, tmp / "txt");
    put(out / "colmap_text" / ("model" + std::to_string(n)),
        join({slurp(tmp / "txt/cameras.txt"), slurp(tmp / "txt/images.txt"), slurp(tmp / "txt/points3D.txt")}));
  }
  // PLY: the writer's binary layout, and an ASCII degree-0 file with normals.
  for (int n : {1, 4}) {
    io::write_gaussian_ply(tmp / "g.ply", make_gaussians(n));
    put(out / "ply" / ("binary" + std::to_string(n)), slurp(tmp / "g.ply"));
  }
  put(out / "ply" / "ascii",
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\nproperty float f_dc_0\nproperty float f_dc_1\n"
      "property float f_dc_2\nproperty float opacity\nproperty float scale_0\nproperty float scale_1\n"
      "property float scale_2\nproperty float rot_0\nproperty float rot_1\nproperty float rot_2\n"
      "property float rot_3\nend_header\n0 0 0 0 0 0 0.1 0.2 0.3 0.5 -2 -2 -2 1 0 0 0\n"
      "1 2 3 0 0 0 0.1 0.2 0.3 0.5 -2 -2 -2 1 0 0 0\n");
  // Events and exposures.
  io::write_events_txt(tmp / "events.txt", make_events(12, 8, 6));
  put(out / "events_txt" / "events", slurp(tmp / "events.txt"));
  io::write_exposures(tmp / "exposures.txt", {{"a.png", 0.0, 0.004}, {"b.png", 0.005, 0.009}});
  put(out / "events_txt" / "exposures", slurp(tmp / "exposures.txt"));
  for (int n : {1, 20}) {
    io::write_events_h5(tmp / "events.h5", make_events(n, 8, 6));
    put(out / "events_h5" / ("events" + std::to_string(n)), slurp(tmp / "events.h5"));
  }
  // TUM: what a run writes (sections, t = k + u).
  {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.block<3, 3>(0, 0) = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    T.block<3, 1>(0, 3) = Eigen::Vector3d(0.5, -1, 2);
    put(out / "tum" / "run", "# trajectories\n# 0 a.png\n" + io::tum_line(0, T) + io::tum_line(1, T) + "# 1 b.png\n" +
                                 io::tum_line(1, T) + io::tum_line(1.5, T));
  }
  // npy: the writer's float64, and LLFF poses_bounds for the scene target.
  io::write_npy(tmp / "a.npy", {2, 3}, {1, 2, 3, 4, 5, 6});
  put(out / "npy" / "f8_2x3", slurp(tmp / "a.npy"));
  io::write_npy(tmp / "b.npy", {4}, {1, 2, 3, 4});
  put(out / "npy" / "f8_4", slurp(tmp / "b.npy"));
  fs::create_directories(tmp / "llff");
  io::write_llff_poses(tmp / "llff", make_model(2), {"a.png", "b.png"}, {{0.5, 5.0}, {0.6, 6.0}});
  const std::string pb = slurp(tmp / "llff/poses_bounds.npy");
  put(out / "npy" / "poses_bounds", pb);
  // LLFF: selector byte (2 images, 8x6) + poses_bounds.npy, alone (17 columns) and with
  // hwf_cxcy.npy (14 columns: the hwf column dropped).
  put(out / "llff" / "pb17", std::string(1, '\1') + pb);
  {
    const io::NpyArray a17 = io::read_npy(tmp / "llff/poses_bounds.npy");
    std::vector<double> d14;
    for (size_t i = 0; i < a17.shape[0]; ++i)
      for (size_t c = 0; c < 17; ++c)
        if (c != 4 && c != 9 && c != 14) d14.push_back(a17.at(i, c));
    io::write_npy(tmp / "llff/pb14.npy", {a17.shape[0], 14}, d14);
    io::write_npy(tmp / "llff/k.npy", {6}, {6, 8, 7.5, 7.0, 4.0, 3.0});
    put(out / "llff" / "pb14_k",
        std::string(1, '\1') + join({slurp(tmp / "llff/pb14.npy"), slurp(tmp / "llff/k.npy")}));
  }
  // EXIF: APP1 with a little-endian TIFF (IFD0 -> Exif IFD -> 0xA405 = 28 mm), and a big-endian one
  // after an APP0 segment with the tag second in the Exif IFD.
  {
    const auto jpeg = [](std::string app1_tiff, const std::string& before) {
      const std::string app = std::string("Exif\0\0", 6) + app1_tiff;
      const size_t len = app.size() + 2;
      return std::string("\xFF\xD8", 2) + before + "\xFF\xE1" + char(len >> 8) + char(len & 0xFF) + app +
             std::string("\xFF\xDA\0\2", 4);
    };
    const std::string le(
        "II*\0\x08\0\0\0\x01\0"
        "\x69\x87\x04\0\x01\0\0\0\x1A\0\0\0"
        "\0\0\0\0\x01\0"
        "\x05\xA4\x03\0\x01\0\0\0\x1C\0\0\0"
        "\0\0\0\0",
        44);
    put(out / "exif" / "le", jpeg(le, ""));
    const std::string be(
        "MM\0*\0\0\0\x08\0\x01"
        "\x87\x69\0\x04\0\0\0\x01\0\0\0\x1A"
        "\0\0\0\0\0\x02"
        "\x82\x9A\0\x05\0\0\0\x01\0\0\0\0"
        "\xA4\x05\0\x03\0\0\0\x01\0\x32\0\0"
        "\0\0\0\0",
        56);
    put(out / "exif" / "be_app0", jpeg(be, std::string("\xFF\xE0\0\x10JFIF\0\x01\x01\0\0\x01\0\x01\0\0", 18)));
  }
  // Blur paths: comments, blank lines, paths of different lengths.
  put(out / "blur_paths" / "two", "# dx dy per instant\nb.png 0 0 4 2\n\na.png -1 0 1 0 3 3 2.5e-1 -7\n");
  // JSON: a training config and a metrics-like document.
  train::TrainConfig cfg;
  cfg.scene = "scenes/x";
  cfg.out = "runs/x";
  const std::string cfg_json = io::dump_json(train::config_to_json(cfg));
  put(out / "json" / "config", cfg_json);
  put(out / "json" / "misc", "{\"a\": [1, -2.5e-3, true, false, null], \"s\": \"\\u00e9\\n\\\"\", \"o\": {}}\n");
  // Checkpoint: a small archive with every entry kind.
  train::CheckpointArchive a;
  a.f32["means"] = {1, 2, 3, 4, 5, 6};
  a.f64["pose"] = {0.5, -0.25};
  a.i64["iteration"] = {42};
  a.bytes["config"] = cfg_json;
  train::write_checkpoint(tmp / "c.p3d", a);
  put(out / "checkpoint" / "small", slurp(tmp / "c.p3d"));
  // Images: selector byte (0 = .png name, 1 = .jpg name) + the file.
  io::Image im;
  im.width = 5;
  im.height = 3;
  for (int i = 0; i < 5 * 3 * 3; ++i) im.data.push_back(float(i % 7) / 7.0f);
  io::write_image(tmp / "a.png", im, 8);
  put(out / "image" / "png8", std::string(1, '\0') + slurp(tmp / "a.png"));
  io::write_image(tmp / "b.png", im, 16);
  put(out / "image" / "png16", std::string(1, '\0') + slurp(tmp / "b.png"));
  io::write_image(tmp / "c.jpg", im, 8);
  put(out / "image" / "jpg", std::string(1, '\1') + slurp(tmp / "c.jpg"));
  put(out / "exif" / "plain_jpeg", slurp(tmp / "c.jpg"));  // no APP1
  // Scene folder: scene.json, exposures, subframes, poses_bounds.npy.
  const std::string subframes = "a.png 0 0 0 0 0 0 0 1\na.png 1 0.1 0 0 0 0 0 1\nb.png 0.5 0 0 1 0 0 0.7071 0.7071\n";
  put(out / "scene" / "full", join({"{\"name\": \"x\", \"exposure_s\": 0.01, \"licence\": \"CC0\"}\n",
                                    slurp(tmp / "exposures.txt"), subframes, pb}));
  put(out / "scene" / "no_llff", join({"{\"name\": \"x\"}", slurp(tmp / "exposures.txt"), subframes, ""}));
  fs::remove_all(tmp);
  std::cout << "seeds written to " << out.string() << "\n";
  return 0;
}
