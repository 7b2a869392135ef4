#include "core/train/run_outputs.hpp"

#include <sys/resource.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "core/common/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/ply.hpp"
#include "core/io/tum.hpp"

namespace prism3d::train {
namespace fs = std::filesystem;

double peak_rss_mib() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;
}

RunOutputs::RunOutputs(fs::path dir, const TrainingSession& s) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw Error(dir_.string() + ": cannot create the run folder: " + ec.message());
  // A run killed in the middle of a write (kill -9, power loss) leaves its temporary file.
  io::remove_stale_temp_files(dir_);
  io::write_json_file(dir_ / "config.json", config_to_json(s.config()));
  if (!s.dataset().init_model.images.empty()) io::write_colmap_model_binary(s.dataset().init_model, dir_ / "sparse");
}

void RunOutputs::after_iteration(TrainingSession& s) {
  const int every = s.config().checkpoint_every;
  if (every > 0 && s.iteration() % every == 0 && !s.finished()) write_checkpoint(s);
  const int eval_every = s.config().eval_every;
  if (eval_every > 0 && s.iteration() % eval_every == 0) write_progress_eval(s);
}

// Deblur and novel-view quality while training (no test-pose refinement, no images written):
// shows when a run stops improving without waiting for the end.
void RunOutputs::write_progress_eval(TrainingSession& s) {
  EvalOptions o;
  o.nvs_pose_steps = 0;
  const Metrics m = evaluate_session(s, o);
  auto f = [](const std::optional<double>& v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4f", v.value_or(std::nan("")));
    return std::string(b);
  };
  if (eval_csv_.empty()) eval_csv_ = "iteration,deblur_psnr,deblur_ssim,input_psnr,novel_psnr,novel_ssim,ape_rel\n";
  eval_csv_ += std::to_string(s.iteration()) + "," + f(m.deblur_psnr) + "," + f(m.deblur_ssim) + "," + f(m.input_psnr) +
               "," + f(m.novel_psnr) + "," + f(m.novel_ssim) + "," + f(m.ape_rmse_rel) + "\n";
  io::write_file_atomic(dir_ / "eval.csv", eval_csv_);
}

void RunOutputs::write_checkpoint(const TrainingSession& s) {
  s.save_checkpoint(dir_ / "checkpoint.p3d");
  write_log(s);
}

void RunOutputs::write_log(const TrainingSession& s) {
  std::ostringstream out;
  out << "iteration,loss,psnr_blur,gaussians,seconds\n";
  char line[160];
  for (const auto& h : s.history()) {
    std::snprintf(line, sizeof line, "%d,%.6f,%.4f,%d,%.3f\n", h.iteration, h.loss, h.psnr_blur, h.gaussians,
                  h.seconds);
    out << line;
  }
  io::write_file_atomic(dir_ / "log.csv", out.str());
}

// TUM lines `t tx ty tz qx qy qz qw` (camera-to-world), t = image index + u.
void RunOutputs::write_trajectories(const TrainingSession& s) {
  std::ostringstream out;
  out << "# PRISM3D exposure trajectories: t = image_index + u, camera-to-world, OpenCV axes\n";
  const int n = s.config().virtual_views;
  const auto us = math::Trajectory::sample_times(n);
  for (size_t k = 0; k < s.trajectories().size(); ++k) {
    out << "# " << k << " " << s.dataset().views[k].name << "\n";
    for (double u : us) out << io::tum_line(k + u, s.trajectories()[k]->pose(u));
  }
  io::write_file_atomic(dir_ / "trajectories.tum", out.str());
}

io::Json metrics_to_json(const Metrics& m, const TrainingSession& s, double rss) {
  io::Json j = io::Json::object();
  j["scene"] = s.dataset().scene.filename().string();
  j["iterations"] = s.iteration();
  j["seconds"] = s.seconds();
  j["gaussians"] = static_cast<double>(s.gaussians().size());
  j["peak_rss_mib"] = rss;
  j["nan_steps_skipped"] = s.nan_steps_skipped();
  auto put = [](io::Json& obj, const char* k, const std::optional<double>& v) {
    if (v) obj[k] = *v;  // keys that cannot be computed are absent, never zero
  };
  io::Json deblur = io::Json::object();
  put(deblur, "psnr", m.deblur_psnr);
  put(deblur, "ssim", m.deblur_ssim);
  put(deblur, "input_psnr", m.input_psnr);
  put(deblur, "input_ssim", m.input_ssim);
  if (deblur.size()) j["deblur"] = deblur;
  io::Json novel = io::Json::object();
  put(novel, "psnr", m.novel_psnr);
  put(novel, "ssim", m.novel_ssim);
  put(novel, "psnr_pose_refined", m.novel_psnr_refined);
  put(novel, "ssim_pose_refined", m.novel_ssim_refined);
  if (novel.size()) j["novel"] = novel;
  io::Json poses = io::Json::object();
  poses["registered"] = m.registered;
  poses["total"] = m.total;
  put(poses, "ape_rmse", m.ape_rmse);
  put(poses, "ape_rmse_rel", m.ape_rmse_rel);
  put(poses, "rot_err_deg", m.rot_err_deg);
  put(poses, "rot_err_aligned_deg", m.rot_err_aligned_deg);
  j["poses"] = poses;
  io::Json cfg = io::Json::object();
  cfg["traj"] = to_string(s.config().traj);
  cfg["densify"] = to_string(s.config().densify);
  cfg["virtual_views"] = s.config().virtual_views;
  cfg["init"] = to_string(s.config().init);
  cfg["events"] = s.config().events;
  j["config"] = cfg;
  io::Json per = io::Json::array();
  for (const auto& d : m.deblur_per_image) {
    io::Json e = io::Json::object();
    e["name"] = d.name, e["psnr"] = d.psnr, e["ssim"] = d.ssim;
    per.push_back(e);
  }
  if (per.size()) j["deblur_per_image"] = per;
  // PRISM3D-E: the EDI images' contrast thresholds (RUN/edi/edi.json) and their spread.
  const events::EdiThresholds& t = s.dataset().edi_thresholds;
  if (!t.per_image.empty()) {
    io::Json edi = io::Json::object();
    edi["median_c"] = t.median_c;
    edi["c_q25"] = t.q25_c;
    edi["c_q75"] = t.q75_c;
    edi["c_min"] = t.min_c;
    edi["c_max"] = t.max_c;
    io::Json cs = io::Json::array();
    for (const auto& [name, c] : t.per_image) {
      io::Json e = io::Json::object();
      e["name"] = name, e["c"] = c;
      cs.push_back(e);
    }
    edi["per_image"] = cs;
    j["edi"] = edi;
  }
  return j;
}

void RunOutputs::finish(TrainingSession& s) {
  write_checkpoint(s);
  io::write_gaussian_ply(dir_ / "point_cloud.ply", s.gaussians());
  write_trajectories(s);
  EvalOptions eo;
  eo.nvs_pose_steps = s.config().nvs_pose_steps;
  eo.deblurred_dir = dir_ / "deblurred";
  eo.novel_dir = dir_ / "novel";
  fs::create_directories(eo.deblurred_dir);
  if (!s.dataset().gt.test_images.empty()) fs::create_directories(eo.novel_dir);
  Metrics m = evaluate_session(s, eo);
  io::write_json_file(dir_ / "metrics.json", metrics_to_json(m, s, peak_rss_mib()));
}

}  // namespace prism3d::train
