#include "core/train/dataset.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <fstream>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/common/error.hpp"
#include "core/common/log.hpp"
#include "core/events/edi_scene.hpp"
#include "core/io/scene.hpp"
#include "core/sfm/initialize.hpp"

namespace prism3d::train {
namespace fs = std::filesystem;

namespace {

// A COLMAP camera as the pinhole the rasterizer renders with, plus the lens distortion its
// images have to lose first (COLMAP's mapper estimates SIMPLE_RADIAL by default).
struct ModelCamera {
  render::Camera pinhole;
  std::vector<double> dist;  // OpenCV order k1, k2, p1, p2; empty: no distortion
};

ModelCamera pinhole_from(const math::CameraIntrinsics& c, const fs::path& where) {
  ModelCamera out;
  render::Camera& cam = out.pinhole;
  cam.width = static_cast<int>(c.width);
  cam.height = static_cast<int>(c.height);
  const auto& p = c.params;
  switch (c.model) {
    case math::CameraModel::kSimplePinhole:
    case math::CameraModel::kSimpleRadial:
    case math::CameraModel::kRadial:
      cam.fx = cam.fy = p[0];
      cam.cx = p[1];
      cam.cy = p[2];
      if (c.model == math::CameraModel::kSimpleRadial) out.dist = {p[3], 0, 0, 0};
      if (c.model == math::CameraModel::kRadial) out.dist = {p[3], p[4], 0, 0};
      break;
    case math::CameraModel::kPinhole:
    case math::CameraModel::kOpenCV:
      cam.fx = p[0];
      cam.fy = p[1];
      cam.cx = p[2];
      cam.cy = p[3];
      if (c.model == math::CameraModel::kOpenCV) out.dist = {p[4], p[5], p[6], p[7]};
      break;
    default:
      throw Error(where.string() + ": camera " + std::to_string(c.camera_id) + " uses model " +
                  std::string(math::camera_model_info(c.model).name) +
                  "; training supports PINHOLE, SIMPLE_PINHOLE, SIMPLE_RADIAL, RADIAL and OPENCV "
                  "(undistort fisheye images first)");
  }
  if (std::all_of(out.dist.begin(), out.dist.end(), [](double k) { return k == 0; })) out.dist.clear();
  return out;
}

// The image as the pinhole camera of the same focal length and principal point sees it, as
// COLMAP's image_undistorter makes it (without cropping: edge pixels are repeated where the
// lens saw nothing, a pixel or two for the distortion SfM estimates). COLMAP's pixel centres are
// at +0.5, OpenCV's at integers: the principal point moves by half a pixel. Not
// math::make_undistort_maps: that one crops to the valid rectangle and so changes the image size
// and principal point, while deblur evaluation compares renders pixel for pixel with gt/sharp
// at the original size; giving it a keep-size option would let the two share one map builder.
io::Image undistort_image(const io::Image& image, const render::Camera& cam, const std::vector<double>& dist) {
  const cv::Matx33d K(cam.fx, 0, cam.cx - 0.5, 0, cam.fy, cam.cy - 0.5, 0, 0, 1);
  cv::Mat map_x, map_y;
  cv::initUndistortRectifyMap(K, dist, cv::noArray(), K, cv::Size(image.width, image.height), CV_32FC1, map_x, map_y);
  cv::Mat src(image.height, image.width, CV_32FC3, const_cast<float*>(image.data.data()));
  io::Image out;
  out.width = image.width;
  out.height = image.height;
  out.data.resize(image.data.size());
  cv::Mat dst(out.height, out.width, CV_32FC3, out.data.data());
  cv::remap(src, dst, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

render::Camera scaled(render::Camera cam, int factor, int width, int height) {
  // Area downsampling by an integer factor keeps pixel-centre geometry: x' = x / factor.
  cam.fx /= factor;
  cam.fy /= factor;
  cam.cx /= factor;
  cam.cy /= factor;
  cam.width = width;
  cam.height = height;
  return cam;
}

std::vector<std::vector<std::pair<double, Eigen::Matrix4d>>> subframes_per_view(const fs::path& file,
                                                                                const std::vector<TrainView>& views) {
  std::vector<std::vector<std::pair<double, Eigen::Matrix4d>>> out(views.size());
  if (!fs::exists(file)) return out;
  auto all = io::read_subframes(file);
  for (size_t i = 0; i < views.size(); ++i) {
    auto it = all.find(views[i].name);
    if (it == all.end()) continue;
    for (const auto& sf : it->second) out[i].emplace_back(sf.u, sf.c2w);
  }
  return out;
}

}  // namespace

Eigen::Matrix4d c2w_from_colmap(const Eigen::Vector4d& q, const Eigen::Vector3d& t) {
  Eigen::Matrix3d R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.block<3, 3>(0, 0) = R.transpose();
  T.block<3, 1>(0, 3) = -R.transpose() * t;
  return T;
}

render::Camera camera_from_c2w(const render::Camera& intr, const Eigen::Matrix4d& T_wc) {
  render::Camera cam = intr;
  cam.R = T_wc.block<3, 3>(0, 0).transpose();
  cam.t = -cam.R * T_wc.block<3, 1>(0, 3);
  return cam;
}

io::Image downsample_image(const io::Image& image, int factor) {
  if (factor <= 1) return image;
  cv::Mat src(image.height, image.width, CV_32FC3, const_cast<float*>(image.data.data()));
  cv::Mat dst;
  cv::resize(src, dst, cv::Size(image.width / factor, image.height / factor), 0, 0, cv::INTER_AREA);
  io::Image out;
  out.width = dst.cols;
  out.height = dst.rows;
  out.data.assign(dst.ptr<float>(), dst.ptr<float>() + static_cast<size_t>(dst.total()) * 3);
  return out;
}

io::Image view_image(const fs::path& path, const TrainDataset& ds) {
  io::Image img = io::read_image(path);
  const render::Camera& cam = ds.full_camera;
  if (img.width != cam.width || img.height != cam.height)
    throw Error(path.string() + ": image is " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                " but its camera says " + std::to_string(cam.width) + "x" + std::to_string(cam.height));
  if (!ds.distortion.empty()) img = undistort_image(img, cam, ds.distortion);
  return downsample_image(img, ds.downsample);
}

namespace {

// What load_train_dataset runs when it makes the initial model itself.
struct ModelSource {
  sfm::InitOptions sfm;        // builtin | colmap (method set from init)
  bool events = false;         // on EDI images of the events
  bool edi_threshold = false;  // estimate the EDI threshold even without events
};

TrainDataset load_dataset(const fs::path& scene, InitSource init, int downsample, const fs::path& model_override,
                          std::size_t max_image_bytes, int max_side, const ModelSource& source) {
  if (!fs::is_directory(scene)) throw Error(scene.string() + ": no such scene folder");
  if (downsample < 1) throw Error("--downsample must be >= 1");
  TrainDataset ds;
  ds.scene = scene;
  ds.downsample = downsample;
  ds.init_method = to_string(init);

  fs::path model_dir;
  bool have_model = false;
  const bool runs_sfm = model_override.empty() && (init == InitSource::kBuiltin || init == InitSource::kColmap);
  if (source.events && model_override.empty() && !runs_sfm)
    throw Error(std::string("--events initializes from the EDI images: use --init builtin or colmap, not ") +
                to_string(init));
  if (!model_override.empty()) {
    model_dir = model_override;
  } else if (runs_sfm) {
    // Robust initialisation runs here (dense-flow SfM, or COLMAP as the baseline); the result is
    // kept in RUN/sparse by the run outputs.
    sfm::InitOptions so = source.sfm;
    so.method = init == InitSource::kBuiltin ? sfm::InitMethod::kBuiltin : sfm::InitMethod::kColmap;
    sfm::InitResult r = source.events ? sfm::initialize_from_events(scene, so) : sfm::initialize(scene, so);
    if (source.events) {
      // The model beside the EDI images it came from, as `init --events` leaves them.
      io::write_colmap_model_binary(r.model, so.events.edi_dir / "sparse");
      ds.edi_median_c = r.stats.edi_median_c;
      ds.edi_thresholds = events::read_edi_thresholds(so.events.edi_dir / "edi.json");
      if (!so.quiet)
        logf(LogLevel::kInfo, "train: initialized from EDI images (%s): %d/%d registered", r.stats.method.c_str(),
             r.stats.registered_images, r.stats.total_images);
    }
    ds.init_model = std::move(r.model);
    model_dir = sfm::scene_image_paths(scene).front().parent_path();
    have_model = true;
  } else if (init == InitSource::kImport) {
    model_dir = io::find_colmap_model_dir(scene);
    if (model_dir.empty())
      throw Error(scene.string() + ": --init import needs a COLMAP/VGGSfM model in sparse/0 or sparse/");
  } else if (init == InitSource::kGtOracle) {
    model_dir = scene / "gt" / "sparse";
    if (!fs::is_directory(model_dir))
      throw Error(scene.string() + ": --init gt-oracle needs gt/sparse (ground-truth model)");
  }
  if (!have_model) ds.init_model = io::read_colmap_model(model_dir);
  const auto& model = ds.init_model;
  if (model.cameras.empty()) throw Error(model_dir.string() + ": model has no cameras");

  std::map<std::string, const io::ColmapImage*> by_name;
  for (const auto& [id, im] : model.images) by_name[im.name] = &im;

  std::optional<render::Camera> full_cam;
  const auto image_paths = sfm::scene_image_paths(scene);  // names the folder when it has none
  const fs::path image_dir = image_paths.front().parent_path();
  {
    const io::ImageSize first = io::read_image_size(image_paths.front());
    ds.downsample = downsample = training_factor(first.width, first.height, downsample, max_side);
    if (!source.sfm.quiet && downsample > 1 && max_side > 0 && std::max(first.width, first.height) > max_side)
      logf(LogLevel::kInfo, "train: %dx%d images trained at 1/%d (%dx%d; --max-train-side %d, --downsample)",
           first.width, first.height, downsample, first.width / downsample, first.height / downsample, max_side);
  }
  if (max_image_bytes > 0) {
    std::size_t bytes = 0, n = 0;
    for (const auto& path : image_paths) {
      if (!by_name.count(path.filename().string())) continue;
      const io::ImageSize sz = io::read_image_size(path);
      bytes += std::size_t(sz.width / downsample) * std::size_t(sz.height / downsample) * 3 * sizeof(float);
      ++n;
    }
    if (bytes > max_image_bytes) {
      const auto mb = [](std::size_t b) { return std::to_string((b + (1u << 20) - 1) >> 20); };
      throw Error(image_dir.string() + ": the " + std::to_string(n) + " training images need " + mb(bytes) +
                  " MB decoded at --downsample " + std::to_string(downsample) + ", over --max-image-mb " +
                  mb(max_image_bytes) + " (raise --downsample or the limit)");
    }
  }
  for (const auto& path : image_paths) {
    const std::string name = path.filename().string();
    auto it = by_name.find(name);
    if (it == by_name.end()) continue;  // not registered by the initialiser: not trained on
    const io::ColmapImage& im = *it->second;
    auto cam_it = model.cameras.find(im.camera_id);
    if (cam_it == model.cameras.end())
      throw Error(model_dir.string() + ": image " + name + " names missing camera " + std::to_string(im.camera_id));
    const ModelCamera mc = pinhole_from(cam_it->second, model_dir);
    const render::Camera& cam = mc.pinhole;
    if (full_cam && (full_cam->width != cam.width || std::abs(full_cam->fx - cam.fx) > 1e-6 * cam.fx))
      throw Error(model_dir.string() + ": images use different intrinsics; one shared camera is supported");
    full_cam = cam;
    ds.full_camera = cam;
    ds.distortion = mc.dist;
    TrainView v;
    v.name = name;
    v.image = view_image(path, ds);
    v.T_wc_init = c2w_from_colmap(im.qvec, im.tvec);
    fs::path sharp = scene / "gt" / "sharp" / name;
    if (fs::exists(sharp)) v.gt_sharp = sharp;
    ds.views.push_back(std::move(v));
  }
  if (ds.views.empty())
    throw Error(model_dir.string() + ": the model names none of the images in " + image_dir.string());
  // A pose without its image is a broken scene (renamed or deleted file), not a skipped view.
  for (const auto& [name, im] : by_name) {
    bool found = false;
    for (const auto& v : ds.views) found = found || v.name == name;
    if (!found)
      throw Error(model_dir.string() + ": image " + name + " has a pose in the model but is not in " +
                  image_dir.string());
  }
  if (ds.views.size() < 2)
    throw Error(scene.string() + ": only one registered image (" + ds.views[0].name +
                "); a 3D reconstruction needs at least two views");
  ds.camera = scaled(*full_cam, downsample, ds.views[0].image.width, ds.views[0].image.height);

  for (const auto& [id, p] : model.points) {
    ds.points.push_back(p.xyz);
    ds.colors.push_back(p.rgb);
  }

  // Ground truth, for evaluation only.
  fs::path gt_sparse = scene / "gt" / "sparse";
  if (fs::is_directory(gt_sparse)) {
    io::ColmapModel gt = init == InitSource::kGtOracle ? model : io::read_colmap_model(gt_sparse);
    std::map<std::string, const io::ColmapImage*> gt_by_name;
    for (const auto& [id, im] : gt.images) gt_by_name[im.name] = &im;
    ds.gt.has_poses = true;
    for (const auto& v : ds.views) {
      auto it = gt_by_name.find(v.name);
      if (it == gt_by_name.end()) {
        ds.gt.has_poses = false;
        break;
      }
      ds.gt.T_wc.push_back(c2w_from_colmap(it->second->qvec, it->second->tvec));
    }
    if (!ds.gt.has_poses) ds.gt.T_wc.clear();
  }
  ds.gt.subframes = subframes_per_view(scene / "gt" / "subframes.txt", ds.views);
  fs::path test_sparse = scene / "gt" / "test" / "sparse";
  if (fs::is_directory(test_sparse) && fs::is_directory(scene / "gt" / "test" / "images")) {
    io::ColmapModel test = io::read_colmap_model(test_sparse);
    std::vector<const io::ColmapImage*> ims;
    for (const auto& [id, im] : test.images) ims.push_back(&im);
    std::sort(ims.begin(), ims.end(), [](auto* a, auto* b) { return a->name < b->name; });
    for (const auto* im : ims) {
      fs::path p = scene / "gt" / "test" / "images" / im->name;
      if (!fs::exists(p))
        throw Error(test_sparse.string() + ": test image " + im->name + " not found in " + p.parent_path().string());
      const ModelCamera tm = pinhole_from(test.cameras.at(im->camera_id), test_sparse);
      if (!tm.dist.empty())
        throw Error(test_sparse.string() + ": test views need a pinhole camera (they are the sharp ground truth)");
      const render::Camera& tc = tm.pinhole;
      ds.gt.test_camera = scaled(tc, downsample, tc.width / downsample, tc.height / downsample);
      ds.gt.test_names.push_back(im->name);
      ds.gt.test_images.push_back(p);
      ds.gt.test_T_wc.push_back(c2w_from_colmap(im->qvec, im->tvec));
    }
  }
  if (source.edi_threshold) {
    if (!source.events) {
      ds.edi_median_c =
          events::write_edi_scene(scene, source.sfm.events.edi_dir, source.sfm.events.edi, source.sfm.quiet).median_c;
      ds.edi_thresholds = events::read_edi_thresholds(source.sfm.events.edi_dir / "edi.json");
    }
    if (!source.sfm.quiet && ds.edi_median_c > 0)
      logf(LogLevel::kInfo, "train: event loss with c = %.4f (median EDI estimate)", ds.edi_median_c);
  }
  return ds;
}

}  // namespace

int training_factor(int width, int height, int downsample, int max_side) {
  if (max_side <= 0) return downsample;
  const int side = std::max(width, height);
  return std::max(downsample, (side + max_side - 1) / max_side);
}

TrainDataset load_train_dataset(const fs::path& scene, InitSource init, int downsample, const fs::path& model_override,
                                std::size_t max_image_bytes, int max_side) {
  return load_dataset(scene, init, downsample, model_override, max_image_bytes, max_side, ModelSource{});
}

TrainDataset load_train_dataset(const TrainConfig& config, const fs::path& model_override) {
  ModelSource source;
  source.sfm = config.sfm;
  if (source.sfm.events.edi_dir.empty())
    source.sfm.events.edi_dir = config.out.empty() ? events::temporary_edi_folder() : fs::path(config.out) / "edi";
  source.events = config.events;
  // A resumed run keeps the threshold its config.json says.
  source.edi_threshold = config.event_loss && !(config.event_c > 0) && config.resume.empty();
  return load_dataset(config.scene, config.init, config.downsample, model_override,
                      std::size_t(std::max(0, config.max_image_mb)) << 20, config.max_train_side, source);
}

}  // namespace prism3d::train
