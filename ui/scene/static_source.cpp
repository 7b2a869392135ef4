#include <Eigen/Geometry>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "core/common/error.hpp"
#include "core/io/tum.hpp"
#include "core/io/colmap_model.hpp"
#include "core/io/json.hpp"
#include "core/io/ply.hpp"
#include "core/render/gaussian_rows.hpp"
#include "ui/scene/scene_source.hpp"

namespace prism3d::ui {
namespace fs = std::filesystem;

namespace {

class StaticSource final : public SceneSource {
 public:
  StaticSource(std::shared_ptr<train::Snapshot> snap, std::string label, fs::path scene_dir = {})
      : snap_(std::move(snap)), label_(std::move(label)), scene_dir_(std::move(scene_dir)) {}

  std::shared_ptr<const train::Snapshot> snapshot() const override {
    std::lock_guard lock(mutex_);
    return snap_;
  }
  std::string label() const override { return label_; }
  fs::path scene_dir() const override { return scene_dir_; }
  void set_scene_dir(fs::path dir) { scene_dir_ = std::move(dir); }
  fs::path run_dir() const override { return run_dir_; }
  void set_run_dir(fs::path dir) { run_dir_ = std::move(dir); }
  std::map<std::string, ViewScore> view_scores() const override { return scores_; }
  void set_view_scores(std::map<std::string, ViewScore> scores) { scores_ = std::move(scores); }

  void delete_gaussians(std::vector<std::uint64_t> ids) override {
    std::lock_guard lock(mutex_);
    const auto& g = *snap_->gaussians;
    const std::vector<std::uint8_t> drop = render::rows_with_ids(g, ids);
    auto kept = std::make_shared<render::Gaussians>(render::select_unmasked_rows(g, drop));
    if (kept->size() == g.size()) return;
    undo_.push_back(snap_->gaussians);  // snapshots are immutable: the old pointer is the undo
    if (undo_.size() > kUndoDepth) undo_.erase(undo_.begin());
    publish(std::move(kept));
  }
  void undo_delete() override {
    std::lock_guard lock(mutex_);
    if (undo_.empty()) return;
    auto back = std::move(undo_.back());
    undo_.pop_back();
    publish(std::move(back));
  }

 private:
  static constexpr size_t kUndoDepth = 8;
  void publish(std::shared_ptr<const render::Gaussians> g) {  // mutex_ held
    auto next = std::make_shared<train::Snapshot>(*snap_);
    next->gaussians = std::move(g);
    next->version = snap_->version + 1;
    next->gaussians_version = snap_->gaussians_version + 1;
    next->undo_depth = int(undo_.size());
    snap_ = std::move(next);
  }

  std::vector<std::shared_ptr<const render::Gaussians>> undo_;
  mutable std::mutex mutex_;
  std::shared_ptr<const train::Snapshot> snap_;
  std::string label_;
  fs::path scene_dir_;
  fs::path run_dir_;
  std::map<std::string, ViewScore> scores_;
};

// The scene a run was trained on (RUN/config.json "scene"), so the strip can show its blurry
// inputs and GT: as written (relative to the working directory), else relative to an ancestor
// of the run. Empty when unknown or gone; a broken config.json only loses the input images.
fs::path scene_of_run(const fs::path& run) {
  if (!fs::exists(run / "config.json")) return {};
  try {
    const fs::path scene = io::read_json_file(run / "config.json").string_or("scene", "");
    if (scene.empty()) return {};
    if (fs::is_directory(scene / "images")) return scene;
    if (scene.is_absolute()) return {};
    // Relative to the directory training ran in: some ancestor of the run folder.
    for (fs::path a = fs::absolute(run).parent_path(); !a.empty(); a = a.parent_path()) {
      if (fs::is_directory(a / scene / "images")) return a / scene;
      if (a == a.root_path()) break;
    }
  } catch (const std::exception&) {
  }
  return {};
}

render::Camera pinhole_from(const math::CameraIntrinsics& c) {
  render::Camera cam;
  cam.width = static_cast<int>(c.width);
  cam.height = static_cast<int>(c.height);
  const auto& p = c.params;
  const bool single_focal = c.model == math::CameraModel::kSimplePinhole ||
                            c.model == math::CameraModel::kSimpleRadial || c.model == math::CameraModel::kRadial ||
                            c.model == math::CameraModel::kSimpleRadialFisheye ||
                            c.model == math::CameraModel::kRadialFisheye;
  if (single_focal && p.size() >= 3) {
    cam.fx = cam.fy = p[0];
    cam.cx = p[1];
    cam.cy = p[2];
  } else if (p.size() >= 4) {
    cam.fx = p[0];
    cam.fy = p[1];
    cam.cx = p[2];
    cam.cy = p[3];
  }
  return cam;
}

}  // namespace

std::vector<train::ImageTrajectory> read_tum_trajectories(const fs::path& file) {
  const io::TumFile tum = io::read_tum(file);
  std::map<int, std::vector<std::pair<double, Eigen::Matrix4d>>> per_image;
  // A `# K NAME` section (what prism3d writes) decides the image: t = K + u with u = 1 is still K.
  for (const auto& p : tum.poses) {
    const int k = p.section >= 0 ? p.section : static_cast<int>(std::floor(p.t + 1e-9));
    per_image[k].emplace_back(p.t - k, p.T_wc);
  }
  const auto& names = tum.section_names;
  std::vector<train::ImageTrajectory> out;
  for (auto& [k, poses] : per_image) {
    std::stable_sort(poses.begin(), poses.end(), [](auto& a, auto& b) { return a.first < b.first; });
    train::ImageTrajectory tr;
    tr.name = names.count(k) ? names.at(k) : "image " + std::to_string(k);
    for (auto& p : poses) tr.virtual_poses.push_back(p.second);
    tr.init_pose = tr.virtual_poses[tr.virtual_poses.size() / 2];
    out.push_back(std::move(tr));
  }
  return out;
}

std::shared_ptr<SceneSource> make_static_source(render::Gaussians g, int sh_degree, std::string label,
                                                std::vector<train::ImageTrajectory> trajectories,
                                                render::Camera intrinsics) {
  auto snap = std::make_shared<train::Snapshot>();
  snap->version = 1;
  snap->gaussians_version = 1;
  snap->state = train::TrainerState::kIdle;
  snap->sh_degree = sh_degree;
  if (!g.has_ids()) render::assign_gaussian_ids(g);
  snap->gaussians = std::make_shared<render::Gaussians>(std::move(g));
  snap->trajectories = std::move(trajectories);
  snap->intrinsics = intrinsics;
  return std::make_shared<StaticSource>(std::move(snap), std::move(label));
}

std::shared_ptr<SceneSource> open_static_source(const fs::path& path) {
  if (fs::is_directory(path)) {
    const fs::path ply = path / "point_cloud.ply";
    if (!fs::exists(ply)) throw Error(path.string() + ": not a run folder (no point_cloud.ply) and not a PLY file");
    io::PlyGaussians pg = io::read_gaussian_ply(ply);
    std::vector<train::ImageTrajectory> trajectories;
    if (fs::exists(path / "trajectories.tum")) trajectories = read_tum_trajectories(path / "trajectories.tum");
    render::Camera intr;
    std::vector<Eigen::Vector3f> points;
    std::vector<Eigen::Matrix<unsigned char, 3, 1>> colors;
    if (fs::exists(path / "sparse") && io::is_colmap_model_dir(path / "sparse")) {
      const io::ColmapModel model = io::read_colmap_model(path / "sparse");
      if (!model.cameras.empty()) intr = pinhole_from(model.cameras.begin()->second);
      size_t k = 0;
      for (const auto& [id, im] : model.images) {  // image order = id order = view order
        if (k < trajectories.size()) {
          trajectories[k].name = im.name;
          Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
          V.topLeftCorner<3, 3>() =
              Eigen::Quaterniond(im.qvec[0], im.qvec[1], im.qvec[2], im.qvec[3]).normalized().toRotationMatrix();
          V.topRightCorner<3, 1>() = im.tvec;
          trajectories[k].init_pose = V.inverse();
        }
        ++k;
      }
      for (const auto& [id, p] : model.points) {
        points.push_back(p.xyz.cast<float>());
        colors.emplace_back(p.rgb[0], p.rgb[1], p.rgb[2]);
      }
    }
    auto src = make_static_source(std::move(pg.gaussians), pg.sh_degree, path.string(), std::move(trajectories), intr);
    static_cast<StaticSource&>(*src).set_scene_dir(scene_of_run(path));
    static_cast<StaticSource&>(*src).set_run_dir(path);
    try {
      static_cast<StaticSource&>(*src).set_view_scores(read_view_scores(path / "metrics.json"));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "studio: %s (the Images panel shows no scores)\n", e.what());
    }
    // SfM points go into the one snapshot before anyone can see it.
    auto snap = std::const_pointer_cast<train::Snapshot>(src->snapshot());
    snap->sfm_points = std::move(points);
    snap->sfm_colors = std::move(colors);
    return src;
  }
  if (!fs::exists(path)) throw Error(path.string() + ": no such file or folder");
  io::PlyGaussians pg = io::read_gaussian_ply(path);
  return make_static_source(std::move(pg.gaussians), pg.sh_degree, path.string());
}

}  // namespace prism3d::ui
