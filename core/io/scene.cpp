#include "core/io/scene.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <set>

#include "core/common/error.hpp"
#include "core/io/byte_reader.hpp"
#include "core/io/image.hpp"
#include "core/io/llff.hpp"

namespace prism3d::io {
namespace fs = std::filesystem;

namespace {

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}
bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

int find_hold(const fs::path& root) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("hold=", 0) != 0) continue;
    int h = 0;
    if (!parse_number(std::string_view(n).substr(5), h) || h <= 0)
      throw Error(e.path().string() + ": expected a file named hold=N with N > 0");
    return h;
  }
  return 0;
}

SceneMeta read_meta(const fs::path& path) {
  SceneMeta m;
  m.raw = read_json_file(path);
  if (!m.raw.is_object()) throw Error(path.string() + ": expected a JSON object");
  m.name = m.raw.string_or("name", "");
  m.blur_level = m.raw.string_or("blur_level", "");
  if (const Json* e = m.raw.find("exposure_s"); e && e->is_number()) m.exposure_s = e->as_number();
  m.source = m.raw.string_or("source", "");
  m.licence = m.raw.string_or("licence", m.raw.string_or("license", ""));
  return m;
}

}  // namespace

std::vector<fs::path> list_images(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!is_dir(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.empty() || n[0] == '.') continue;
    if (e.is_regular_file() && is_image_file(e.path())) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename().string() < b.filename().string(); });
  return out;
}

bool is_scene_folder(const fs::path& root) { return is_dir(root / "images"); }

std::map<std::string, std::vector<SubframePose>> read_subframes(const fs::path& path) {
  const std::string text = read_file_bytes(path);
  TextReader r(text, path.string());
  std::map<std::string, std::vector<SubframePose>> out;
  std::string_view line;
  while (r.next_data_line(line)) {
    const auto tok = split_ws(line);
    if (tok.size() != 9)
      r.fail("expected 'NAME u tx ty tz qx qy qz qw', got " + std::to_string(tok.size()) + " fields");
    SubframePose s;
    s.u = parse_token<double>(r, tok[1], "u");
    if (s.u < 0 || s.u > 1) r.fail("expected u in [0,1], got " + std::string(tok[1]));
    double v[7];
    for (int k = 0; k < 7; ++k) v[k] = parse_token<double>(r, tok[2 + k], "pose value");
    Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (q.norm() < 1e-12) r.fail("quaternion has zero norm");
    s.c2w.topLeftCorner<3, 3>() = q.normalized().toRotationMatrix();
    s.c2w.topRightCorner<3, 1>() = Eigen::Vector3d(v[0], v[1], v[2]);
    out[std::string(tok[0])].push_back(s);
  }
  for (auto& [name, list] : out)
    std::stable_sort(list.begin(), list.end(), [](const SubframePose& a, const SubframePose& b) { return a.u < b.u; });
  return out;
}

SceneFolder load_scene(const fs::path& root_in) {
  const fs::path root = root_in;
  if (!is_dir(root)) throw Error(root.string() + ": scene folder not found");
  const fs::path images_dir = root / "images";
  if (!is_dir(images_dir)) throw Error(root.string() + ": expected an images/ folder in the scene");
  SceneFolder s;
  s.root = root;
  s.images = list_images(images_dir);
  if (s.images.empty()) throw Error(images_dir.string() + ": no PNG or JPEG images found");
  for (const auto& p : s.images) {
    const ImageSize sz = read_image_size(p);
    if (s.width == 0) {
      s.width = sz.width;
      s.height = sz.height;
    } else if (sz.width != s.width || sz.height != s.height) {
      throw Error(p.string() + ": image is " + std::to_string(sz.width) + "x" + std::to_string(sz.height) +
                  ", expected " + std::to_string(s.width) + "x" + std::to_string(s.height) + " like " +
                  s.images.front().filename().string());
    }
    s.image_names.push_back(p.filename().string());
  }
  const std::set<std::string> names(s.image_names.begin(), s.image_names.end());

  // Model: COLMAP when present, else LLFF poses_bounds.npy.
  const bool have_llff = is_file(root / "poses_bounds.npy");
  const int hold = find_hold(root);
  if (const fs::path md = find_colmap_model_dir(root); !md.empty()) {
    s.model_dir = md;
    s.model = read_colmap_model(md);
    s.model_source = ModelSource::kColmap;
    for (const auto& [id, im] : s.model->images) {
      const std::string base = fs::path(im.name).filename().string();
      if (!names.count(im.name) && !names.count(base))
        throw Error(md.string() + ": image " + std::to_string(id) + " '" + im.name + "' is not in " +
                    images_dir.string());
    }
  }
  if (have_llff || hold > 0 || is_dir(root / "images_test")) {
    LlffExtras llff;
    llff.hold = hold;
    llff.test_images = list_images(root / "images_test");
    if (have_llff && s.model_source == ModelSource::kNone) {
      LlffPoses poses = read_llff_poses(root, s.image_names, s.width, s.height);
      s.model = std::move(poses.model);
      llff.bounds = std::move(poses.bounds);
      s.model_source = ModelSource::kLlff;
    }
    s.llff = std::move(llff);
  }

  // Events.
  const fs::path ev_dir = root / "events";
  if (is_dir(ev_dir)) {
    SceneEvents ev;
    for (const char* f : {"events.h5", "events.txt"})
      if (is_file(ev_dir / f)) {
        ev.events_file = ev_dir / f;
        break;
      }
    if (ev.events_file.empty()) throw Error(ev_dir.string() + ": expected events.h5 or events.txt");
    if (is_file(ev_dir / "exposures.txt")) {
      ev.exposures_file = ev_dir / "exposures.txt";
      ev.exposures = read_exposures(ev.exposures_file);
      for (const auto& e : ev.exposures)
        if (!names.count(e.name))
          throw Error(ev.exposures_file.string() + ": exposure for '" + e.name + "', which is not in " +
                      images_dir.string());
    }
    s.events = std::move(ev);
  }

  // Ground truth.
  const fs::path gt_dir = root / "gt";
  if (is_dir(gt_dir)) {
    SceneGroundTruth gt;
    if (is_dir(gt_dir / "sharp")) {
      gt.sharp_dir = gt_dir / "sharp";
      for (const auto& p : list_images(gt.sharp_dir))
        if (!names.count(p.filename().string()))
          throw Error(p.string() + ": sharp image has no blurry counterpart in " + images_dir.string());
    }
    if (is_colmap_model_dir(gt_dir / "sparse")) gt.model_dir = gt_dir / "sparse";
    if (is_file(gt_dir / "subframes.txt")) {
      gt.subframes = read_subframes(gt_dir / "subframes.txt");
      for (const auto& [name, list] : gt.subframes)
        if (!names.count(name))
          throw Error((gt_dir / "subframes.txt").string() + ": subframes for '" + name + "', which is not in " +
                      images_dir.string());
    }
    gt.test_images = list_images(gt_dir / "test" / "images");
    if (is_colmap_model_dir(gt_dir / "test" / "sparse")) gt.test_model_dir = gt_dir / "test" / "sparse";
    s.gt = std::move(gt);
  }

  if (is_file(root / "scene.json")) s.meta = read_meta(root / "scene.json");
  return s;
}

}  // namespace prism3d::io
