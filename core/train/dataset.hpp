#pragma once
// The training data of one run: blurry images at training resolution, the pinhole intrinsics,
// the initial camera-to-world pose of every image, the initial point cloud, and (for evaluation
// only) what gt/ holds. Built from a scene folder and an initialisation method.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/events/edi_report.hpp"
#include "core/io/colmap_model.hpp"
#include "core/io/image.hpp"
#include "core/render/camera.hpp"
#include "core/sfm/init_options.hpp"
#include "core/train/train_config.hpp"

namespace prism3d::train {

struct TrainView {
  std::string name;
  io::Image image;  // blurry input at training resolution
  Eigen::Matrix4d T_wc_init = Eigen::Matrix4d::Identity();
  std::filesystem::path gt_sharp;  // empty when absent
};

struct GroundTruth {
  bool has_poses = false;
  std::vector<Eigen::Matrix4d> T_wc;  // per training view (same order), mid-exposure
  std::vector<std::vector<std::pair<double, Eigen::Matrix4d>>> subframes;  // per view (u, c2w)
  std::vector<std::string> test_names;
  std::vector<std::filesystem::path> test_images;
  std::vector<Eigen::Matrix4d> test_T_wc;
  render::Camera test_camera;  // intrinsics of the test views at training scale
};

struct TrainDataset {
  std::filesystem::path scene;
  render::Camera camera;  // intrinsics at training resolution (R, t unused)
  int downsample = 1;
  // The lens of the images at full size (pinhole, OpenCV k1, k2, p1, p2; empty: none): every
  // image of the training views' camera, gt/sharp included, is undistorted with it (view_image).
  render::Camera full_camera;
  std::vector<double> distortion;
  std::vector<TrainView> views;
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<std::uint8_t, 3>> colors;
  std::string init_method;               // what produced poses and points ("import", "gt-oracle", ...)
  io::ColmapModel init_model;            // the initial model as loaded (written to RUN/sparse)
  double edi_median_c = 0;               // PRISM3D-E: median contrast threshold of the EDI images (0: none made)
  events::EdiThresholds edi_thresholds;  // PRISM3D-E: the EDI images' thresholds (their edi.json), if made
  GroundTruth gt;
};

// init: builtin or colmap (run here), import (SCENE/sparse[/0]) or gt-oracle (gt/sparse: the oracle
// baseline that reads ground-truth poses and points; the paper's "*" rows). Throws prism3d::Error
// naming the file.
// model_override: read the initial model from there instead of running `init` again (a resumed
// or evaluated run uses its own RUN/sparse, so its reference poses are exactly the original ones).
// max_image_bytes > 0: the decoded training images (float RGB at the training resolution) must
// fit, checked from the file headers before anything is decoded.
// max_side > 0: the factor actually used (TrainDataset::downsample) is the smallest one at least
// `downsample` that brings the longest image side to max_side or less (training_factor).
// The images are SCENE/images, or the PNG/JPEG files of SCENE itself when it has no images/.
// They are decoded one at a time (undistorted, then reduced), so only the training-size copies stay.
TrainDataset load_train_dataset(const std::filesystem::path& scene, InitSource init, int downsample,
                                const std::filesystem::path& model_override = {}, std::size_t max_image_bytes = 0,
                                int max_side = 0);

// max(downsample, ceil(longest side / max_side)); downsample when max_side is 0.
int training_factor(int width, int height, int downsample, int max_side);

// The dataset of a training run: config.init on config.scene, builtin and colmap with config.sfm;
// with config.events (PRISM3D-E) they run on EDI images of the events, and with config.event_loss
// and no config.event_c the EDI images' median threshold is estimated (edi_median_c). The EDI
// scene copy goes to config.sfm.events.edi_dir, else RUN/edi, else a temporary folder.
TrainDataset load_train_dataset(const TrainConfig& config, const std::filesystem::path& model_override = {});

// An image of the training views' camera as training sees it: read, undistorted with
// ds.distortion at full size, then reduced by ds.downsample (the training views and the
// gt/sharp images they are scored against go through it alike).
io::Image view_image(const std::filesystem::path& path, const TrainDataset& ds);

// Camera-to-world from a COLMAP world-to-camera (qvec w,x,y,z; tvec) and back.
Eigen::Matrix4d c2w_from_colmap(const Eigen::Vector4d& qvec, const Eigen::Vector3d& tvec);
render::Camera camera_from_c2w(const render::Camera& intrinsics, const Eigen::Matrix4d& T_wc);
// Box-filter downsampling by an integer factor (INTER_AREA), the way images_2/ are made.
io::Image downsample_image(const io::Image& image, int factor);

}  // namespace prism3d::train
