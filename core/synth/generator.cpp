#include "core/synth/generator.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include <sys/stat.h>
#include <unistd.h>

#include "core/common/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/colmap_model.hpp"
#include "core/io/events.hpp"
#include "core/io/image.hpp"
#include "core/synth/colour.hpp"
#include "core/synth/gt_points.hpp"
#include "core/synth/renderer.hpp"
#include "core/synth/shake.hpp"

namespace prism3d::synth {
namespace fs = std::filesystem;
namespace {

std::string view_name(int k) {
  char b[32];
  std::snprintf(b, sizeof b, "view_%03d.png", k);
  return b;
}
std::string test_name(int k) {
  char b[32];
  std::snprintf(b, sizeof b, "test_%03d.png", k);
  return b;
}

void validate(const SynthOptions& o) {
  auto bad = [](const std::string& m) { throw Error("synth: " + m); };
  if (o.out.empty()) bad("--out is required");
  if (o.views < 2 || o.views > 1000) bad("--views must be in 2..1000");
  if (o.subframes < 1 || o.subframes % 2 == 0 || o.subframes > 101)
    bad("--subframes must be odd and in 1..101 (the central one is the mid-exposure frame)");
  if (o.levels.empty()) bad("--levels is empty");
  for (int L : o.levels)
    if (L < 1 || L % 2 == 0 || L > o.subframes)
      bad("--levels: level " + std::to_string(L) + " must be odd and at most --subframes (" +
          std::to_string(o.subframes) + ")");
  if (o.test_views < 0 || o.test_views > o.views) bad("--test-views must be in 0..--views");
  if (o.width < 8 || o.height < 8 || o.width > 4096 || o.height > 4096) bad("--size must be between 8x8 and 4096x4096");
  if (o.exposure_s <= 0 || o.gap_s < 0) bad("--exposure must be positive");
  if (o.shake_trans < 0 || o.shake_rot_deg < 0) bad("--shake-trans/--shake-rot must be >= 0");
}

io::ColmapModel make_model(const Intrinsics& K, const std::vector<Eigen::Isometry3d>& c2w,
                           const std::vector<std::string>& names) {
  io::ColmapModel m;
  math::CameraIntrinsics cam;
  cam.camera_id = 1;
  cam.model = math::CameraModel::kPinhole;
  cam.width = K.width;
  cam.height = K.height;
  cam.params = {K.fx, K.fy, K.cx, K.cy};
  m.cameras[1] = cam;
  for (size_t i = 0; i < c2w.size(); ++i) {
    io::ColmapImage im;
    im.image_id = static_cast<std::uint32_t>(i + 1);
    const Eigen::Isometry3d w2c = c2w[i].inverse();
    const Eigen::Quaterniond q(w2c.linear());
    im.qvec = {q.w(), q.x(), q.y(), q.z()};
    im.tvec = w2c.translation();
    im.camera_id = 1;
    im.name = names[i];
    m.images[im.image_id] = im;
  }
  return m;
}

std::string pose_line(const std::string& name, double u, const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  char b[320];
  std::snprintf(b, sizeof b, "%s %.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", name.c_str(), u, T.translation().x(),
                T.translation().y(), T.translation().z(), q.x(), q.y(), q.z(), q.w());
  return b;
}

// Identical files of several level folders are hard links to one copy (copied when the file
// system cannot link). Either way the previous file is replaced only by a complete new one: the
// link is made under a temporary name and renamed over it, and a copy is an atomic write.
void link_or_copy(const fs::path& from, const fs::path& to) {
  fs::create_directories(to.parent_path());
  const fs::path tmp = to.parent_path() / ("." + to.filename().string() + ".link." + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove(tmp, ec);
  fs::create_hard_link(from, tmp, ec);
  if (!ec) fs::rename(tmp, to, ec);
  if (!ec) return;
  fs::remove(tmp, ec);
  std::ifstream in(from, std::ios::binary);
  io::write_file_atomic(to, std::string(std::istreambuf_iterator<char>(in), {}));
}

std::uint64_t folder_bytes(const std::vector<fs::path>& folders) {
  std::uint64_t total = 0;
  std::set<std::pair<dev_t, ino_t>> seen;  // hard-linked duplicates are counted once
  for (const auto& f : folders)
    for (const auto& e : fs::recursive_directory_iterator(f)) {
      struct stat st {};
      if (!e.is_regular_file() || ::stat(e.path().c_str(), &st) != 0) continue;
      if (seen.insert({st.st_dev, st.st_ino}).second) total += static_cast<std::uint64_t>(st.st_size);
    }
  return total;
}

std::uint64_t name_hash(const std::string& s) {  // FNV-1a: stable across platforms
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

struct Burst {
  std::vector<io::Image> frames;  // linear, F sub-frames
  std::vector<Eigen::Isometry3d> poses;
};

SceneReport generate_scene(Scene scene, const SynthOptions& o, std::uint64_t seed) {
  const auto t_begin = std::chrono::steady_clock::now();
  SceneReport rep;
  rep.name = scene.name;
  SceneRenderer renderer(scene, o.width, o.height, o.supersample);
  if (!scene.path) {
    const auto b = renderer.bounds();
    scene.path = orbit_path(b);
    const double r =
        0.5 * std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
    renderer.set_clip_range(0.02 * r, 20 * r);
    scene.shake_scale = r;
  }
  const Intrinsics K = intrinsics_from_hfov(o.width, o.height, scene.hfov_deg);
  const int F = o.subframes, N = o.views;
  const double trans = o.shake_trans * scene.shake_scale;

  std::vector<fs::path> folders;
  for (int L : o.levels) folders.push_back(o.out / (scene.name + "_L" + std::to_string(L)));
  for (const auto& f : folders) {
    fs::create_directories(f / "images");
    fs::create_directories(f / "gt" / "sharp");
  }
  std::optional<events::EventSimulator> sim;
  if (o.events) sim.emplace(o.width, o.height, o.esim, seed ^ 0xE5E5ull);
  io::EventStream all_events;
  all_events.width = o.width;
  all_events.height = o.height;
  const double cmin = std::min(o.esim.c_pos, o.esim.c_neg);

  std::vector<Eigen::Isometry3d> mid_poses;
  std::vector<io::Image> sharp;  // sRGB
  std::vector<std::vector<float>> depths;
  std::vector<std::string> names;
  std::vector<std::vector<Eigen::Isometry3d>> sub_poses;
  for (int k = 0; k < N; ++k) {
    const auto t_view = std::chrono::steady_clock::now();
    const Eigen::Isometry3d mid = scene.path(static_cast<double>(k) / N);
    const ShakeCurve shake = random_shake(seed * 1000003ull + k, trans, o.shake_rot_deg * scene.shake_rot_scale);
    const double t0 = k * (o.exposure_s + o.gap_s);
    auto u_of = [&](int f) { return F == 1 ? 0.5 : static_cast<double>(f) / (F - 1); };
    Burst burst;
    const int centre = F / 2;
    for (int f = 0; f < F; ++f) {
      const Eigen::Isometry3d T = shake.pose(mid, u_of(f));
      auto fr = renderer.render(K, T, f == centre);
      ++rep.renders;
      if (f == centre) depths.push_back(std::move(fr.depth));
      burst.frames.push_back(std::move(fr.linear));
      burst.poses.push_back(T);
    }
    size_t view_events = 0;
    if (sim) {
      // Adaptive sampling: render the true trajectory in between until the log change per
      // interval is small enough for linear interpolation in time to be faithful.
      const double eps = o.esim.log_eps;
      std::function<void(double, const std::vector<float>&, double, const std::vector<float>&, int)> refine =
          [&](double u0, const std::vector<float>& l0, double u1, const std::vector<float>& l1, int depth) {
            if (depth < o.adaptive_max_depth &&
                events::quantile_abs_difference(l0, l1, o.adaptive_quantile) > o.adaptive_max_change * cmin) {
              const double um = 0.5 * (u0 + u1);
              const auto fr = renderer.render(K, shake.pose(mid, um));
              ++rep.renders;
              const auto lm = events::log_luminance_linear(fr.linear, eps);
              refine(u0, l0, um, lm, depth + 1);
              refine(um, lm, u1, l1, depth + 1);
            } else {
              sim->add_frame(l1, t0 + o.exposure_s * u1);
            }
          };
      std::vector<float> prev = events::log_luminance_linear(burst.frames[0], eps);
      sim->reset(prev, t0);  // each burst is its own segment: no events for the jump between views
      for (int f = 1; f < F; ++f) {
        auto cur = events::log_luminance_linear(burst.frames[f], eps);
        refine(u_of(f - 1), prev, u_of(f), cur, 0);
        prev = std::move(cur);
      }
      auto ev = sim->take_events();
      view_events = ev.size();
      all_events.t.insert(all_events.t.end(), ev.t.begin(), ev.t.end());
      all_events.x.insert(all_events.x.end(), ev.x.begin(), ev.x.end());
      all_events.y.insert(all_events.y.end(), ev.y.begin(), ev.y.end());
      all_events.p.insert(all_events.p.end(), ev.p.begin(), ev.p.end());
    }
    const std::string name = view_name(k);
    names.push_back(name);
    mid_poses.push_back(mid);
    sub_poses.push_back(burst.poses);
    sharp.push_back(to_srgb(burst.frames[centre]));
    const fs::path sharp_path = folders[0] / "gt" / "sharp" / name;
    io::write_image(sharp_path, sharp.back());
    for (size_t l = 0; l < o.levels.size(); ++l) {
      const int L = o.levels[l];
      if (l > 0) link_or_copy(sharp_path, folders[l] / "gt" / "sharp" / name);
      if (L == 1) {
        io::write_image(folders[l] / "images" / name, sharp.back());
        continue;
      }
      std::vector<const io::Image*> used;
      for (int f = (F - L) / 2; f < (F + L) / 2; ++f) used.push_back(&burst.frames[f]);
      io::write_image(folders[l] / "images" / name, to_srgb(mean_image(used)));
    }
    if (o.progress) {
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_view).count();
      char b[200];
      std::snprintf(b, sizeof b, "%s: view %d/%d (%d renders so far, %zu events, %.2f s)", scene.name.c_str(), k + 1, N,
                    rep.renders, view_events, secs);
      o.progress(b);
    }
  }

  // Test views: sharp frames at the midpoints of the path between training views.
  std::vector<Eigen::Isometry3d> test_poses;
  std::vector<std::string> test_names;
  for (int j = 0; j < o.test_views; ++j) {
    const int between = std::min(N - 1, static_cast<int>((j + 0.5) * N / o.test_views));
    test_poses.push_back(scene.path((between + 0.5) / N));
    test_names.push_back(test_name(j));
    auto fr = renderer.render(K, test_poses.back());
    ++rep.renders;
    const fs::path p = folders[0] / "gt" / "test" / "images" / test_names.back();
    fs::create_directories(p.parent_path());
    io::write_image(p, to_srgb(fr.linear));
    for (size_t l = 1; l < folders.size(); ++l)
      link_or_copy(p, folders[l] / "gt" / "test" / "images" / test_names.back());
  }

  // Ground truth models (identical for every level).
  io::ColmapModel gt = make_model(K, mid_poses, names);
  std::vector<ViewObservation> obs;
  for (int k = 0; k < N; ++k) obs.push_back({mid_poses[k], &sharp[k], &depths[k]});
  add_surface_points(gt, K, obs, o.points, seed);
  const io::ColmapModel test_model = make_model(K, test_poses, test_names);
  io::write_colmap_model_text(gt, folders[0] / "gt" / "sparse");
  io::write_colmap_model_text(test_model, folders[0] / "gt" / "test" / "sparse");
  if (o.events) {
    fs::create_directories(folders[0] / "events");
    if (o.events_txt) io::write_events_txt(folders[0] / "events" / "events.txt", all_events);
    io::write_events_h5(folders[0] / "events" / "events.h5", all_events);
    rep.events = all_events.size();
  }
  for (size_t l = 0; l < folders.size(); ++l) {
    const int L = o.levels[l];
    const fs::path& f = folders[l];
    if (l > 0) {
      for (const char* sub : {"gt/sparse", "gt/test/sparse"})
        for (const char* file : {"cameras.txt", "images.txt", "points3D.txt"})
          link_or_copy(folders[0] / sub / file, f / sub / file);
      if (o.events)
        for (const char* file : {"events.txt", "events.h5"})
          if (fs::exists(folders[0] / "events" / file)) link_or_copy(folders[0] / "events" / file, f / "events" / file);
    }
    // Sub-frame poses and exposure windows of the L central sub-frames.
    const int first = (F - L) / 2;
    const double u_first = F == 1 ? 0.5 : double(first) / (F - 1);
    const double u_last = F == 1 ? 0.5 : double(first + L - 1) / (F - 1);
    std::string sub;
    std::vector<io::Exposure> exposures;
    for (int k = 0; k < N; ++k) {
      for (int j = 0; j < L; ++j) {
        const double u = L == 1 ? 0.5 : double(j) / (L - 1);
        sub += pose_line(names[k], u, sub_poses[k][first + j]);
      }
      const double t0 = k * (o.exposure_s + o.gap_s);
      exposures.push_back({names[k], t0 + o.exposure_s * u_first, t0 + o.exposure_s * u_last});
    }
    io::write_file_atomic(f / "gt" / "subframes.txt", sub);
    if (o.events) io::write_exposures(f / "events" / "exposures.txt", exposures);
    const double level_exposure = o.exposure_s * (u_last - u_first);
    char json[512];
    std::snprintf(json, sizeof json,
                  "{\n  \"name\": \"%s_L%d\",\n  \"blur_level\": %d,\n  \"exposure_s\": %.6g,\n"
                  "  \"source\": \"prism3d synth\",\n  \"licence\": \"CC0 procedural\"\n}\n",
                  scene.name.c_str(), L, L, level_exposure);
    io::write_file_atomic(f / "scene.json", std::string(json));
  }
  rep.folders = folders;
  rep.bytes = folder_bytes(folders);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  return rep;
}

}  // namespace

std::vector<SceneReport> generate(const SynthOptions& o) {
  validate(o);
  SceneRenderer::require_display();
  std::vector<SceneReport> reports;
  if (!o.mesh.empty()) {
    reports.push_back(
        generate_scene(make_mesh_scene(o.mesh), o, o.seed * 1000003ull + name_hash(o.mesh.stem().string())));
    return reports;
  }
  std::vector<std::string> presets;
  if (o.preset == "all")
    presets = preset_names();
  else
    presets = {o.preset};
  for (size_t i = 0; i < presets.size(); ++i)
    reports.push_back(generate_scene(make_preset(presets[i], o.seed, o.texture_size), o,
                                     o.seed * 1000003ull + name_hash(presets[i])));
  return reports;
}

}  // namespace prism3d::synth
