#pragma once
// Evaluation of a training session against gt/ (docs/method.md#evaluation, docs/formats.md#metrics): deblurring at
// mid-exposure, novel views at the GT test poses after Sim(3) alignment (and after per-view pose
// refinement with the scene frozen), and the accuracy of the mid-exposure poses.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/io/image.hpp"
#include "core/train/training_session.hpp"

namespace prism3d::train {

struct ImageScore {
  std::string name;
  double psnr = 0, ssim = 0;
};

struct Metrics {
  std::optional<double> deblur_psnr, deblur_ssim, input_psnr, input_ssim;
  std::optional<double> novel_psnr, novel_ssim, novel_psnr_refined, novel_ssim_refined;
  std::optional<double> ape_rmse, ape_rmse_rel, rot_err_deg;
  std::optional<double> rot_err_aligned_deg;  // rotation aligned on its own (eval::ApeResult)
  int registered = 0;
  int total = 0;
  std::vector<ImageScore> deblur_per_image, novel_per_image;
};

struct EvalOptions {
  int nvs_pose_steps = 200;  // 0 disables test-pose refinement
  double nvs_pose_lr = 1e-3;
  // Where to write renders (empty: not written): deblurred/NAME and novel/NAME.
  std::filesystem::path deblurred_dir;
  std::filesystem::path novel_dir;
};

Metrics evaluate_session(TrainingSession& session, const EvalOptions& options);

// Renders the session's Gaussians at a camera with a black background, clamped to [0,1].
io::Image render_image(TrainingSession& session, const render::Camera& cam);

}  // namespace prism3d::train
