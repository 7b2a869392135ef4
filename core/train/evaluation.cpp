#include "core/train/evaluation.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "core/eval/align.hpp"
#include "core/eval/image_metrics.hpp"
#include "core/eval/pose_error.hpp"
#include "core/math/se3.hpp"
#include "core/train/adam.hpp"

namespace prism3d::train {
namespace fs = std::filesystem;

namespace {

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

io::Image load_at(const fs::path& p, int factor, int w, int h) {
  io::Image im = downsample_image(io::read_image(p), factor);
  if (im.width != w || im.height != h)
    throw Error(p.string() + ": ground-truth image size does not match the training views");
  return im;
}

void clamp01(std::vector<float>& v) {
  for (float& x : v) x = std::clamp(x, 0.0f, 1.0f);
}

// Refines a test pose with the scene frozen: Adam on a right perturbation of camera-to-world,
// L1 loss (BAD-Gaussians' NVS protocol, docs/method.md#novel-views).
Eigen::Matrix4d refine_pose(TrainingSession& s, const render::Camera& intr, const Eigen::Matrix4d& T0,
                            const io::Image& target, int steps, double lr) {
  math::Vector6d eps = math::Vector6d::Zero();
  AdamConfig c;
  c.lr = static_cast<float>(lr);
  c.eps = 1e-15f;
  AdamGroup adam(6, c);
  adam.resize_rows(1);
  render::RenderOptions opt;
  opt.sh_degree = s.active_sh_degree();
  const auto& g = s.gaussians();
  render::GaussianGrads scratch;
  scratch.resize(g.size());
  const size_t n = target.data.size();
  for (int it = 0; it < steps; ++it) {
    Eigen::Matrix4d T = T0 * math::se3_exp<double>(eps);
    render::Camera cam = camera_from_c2w(intr, T);
    render::Render r = s.rasterizer().forward(g, cam, opt);
    std::vector<float> d(n);
    for (size_t i = 0; i < n; ++i) {
      float diff = r.color[i] - target.data[i];
      d[i] = (diff > 0 ? 1.0f : diff < 0 ? -1.0f : 0.0f) / static_cast<float>(n);
    }
    render::RenderGradIn in;
    in.d_color = d.data();
    auto b = s.rasterizer().backward(g, cam, opt, r, in, scratch, nullptr);
    math::Vector6d g_right = math::world_to_camera_left_to_c2w_right(b.d_pose);
    math::Vector6d g_eps = math::se3_right_jacobian<double>(eps).transpose() * g_right;
    std::vector<float> p(eps.data(), eps.data() + 6), gr(g_eps.data(), g_eps.data() + 6);
    adam.step(p, gr);
    for (int k = 0; k < 6; ++k) eps[k] = p[k];
  }
  return T0 * math::se3_exp<double>(eps);
}

}  // namespace

io::Image render_image(TrainingSession& s, const render::Camera& cam) {
  render::RenderOptions opt;
  opt.sh_degree = s.active_sh_degree();
  render::Render r = s.rasterizer().forward(s.gaussians(), cam, opt);
  io::Image out;
  out.width = r.width;
  out.height = r.height;
  out.data = std::move(r.color);
  clamp01(out.data);
  return out;
}

Metrics evaluate_session(TrainingSession& s, const EvalOptions& o) {
  Metrics m;
  const auto& ds = s.dataset();
  const int W = ds.camera.width, H = ds.camera.height;
  m.registered = static_cast<int>(ds.views.size());
  m.total = m.registered;
  if (fs::is_directory(ds.scene / "images")) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(ds.scene / "images")) n += e.is_regular_file();
    m.total = n;
  }

  // Deblurring: the latent sharp image at mid-exposure vs gt/sharp.
  std::vector<double> p, q, ip, iq;
  for (size_t k = 0; k < ds.views.size(); ++k) {
    const auto& v = ds.views[k];
    io::Image img = render_image(s, s.view_camera(static_cast<int>(k), 0.5));
    if (!o.deblurred_dir.empty()) io::write_image(o.deblurred_dir / v.name, img);
    if (v.gt_sharp.empty()) continue;
    // Through the lens like the training views: the undistorted render is compared with the
    // undistorted sharp image (a photo's gt/sharp is as its camera took it).
    io::Image gt = view_image(v.gt_sharp, ds);
    if (gt.width != W || gt.height != H)
      throw Error(v.gt_sharp.string() + ": ground-truth image size does not match the training views");
    double ps = eval::psnr(W, H, img.data.data(), gt.data.data());
    double ss = eval::ssim(W, H, img.data.data(), gt.data.data());
    p.push_back(ps);
    q.push_back(ss);
    ip.push_back(eval::psnr(W, H, v.image.data.data(), gt.data.data()));
    iq.push_back(eval::ssim(W, H, v.image.data.data(), gt.data.data()));
    m.deblur_per_image.push_back({v.name, ps, ss});
  }
  if (!p.empty()) {
    m.deblur_psnr = mean(p), m.deblur_ssim = mean(q), m.input_psnr = mean(ip), m.input_ssim = mean(iq);
  }

  // Poses: Sim(3)-aligned mid-exposure camera centres vs GT (monocular SfM has no scale).
  if (!ds.gt.has_poses || ds.views.size() < 3) return m;
  std::vector<Eigen::Matrix4d> est;
  for (size_t k = 0; k < ds.views.size(); ++k) est.push_back(s.trajectories()[k]->pose(0.5));
  const eval::ApeResult ape = eval::compute_ape(est, ds.gt.T_wc, eval::AlignMode::kSim3);
  m.ape_rmse = ape.translation.rmse;
  if (ape.gt_radius > 0) m.ape_rmse_rel = ape.relative_rmse;
  m.rot_err_deg = ape.rotation_deg.mean;
  m.rot_err_aligned_deg = ape.rotation_aligned_deg.mean;

  // Novel views: GT test poses mapped into the trained frame by the inverse of the whole-pose
  // alignment: the centres' one leaves the roll about a nearly straight path (forward motion) free.
  if (ds.gt.test_images.empty()) return m;
  const eval::Similarity3 S = eval::align_poses(est, ds.gt.T_wc);
  std::vector<double> np, nq, rp, rq;
  for (size_t t = 0; t < ds.gt.test_images.size(); ++t) {
    const Eigen::Matrix4d& Tg = ds.gt.test_T_wc[t];
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.block<3, 3>(0, 0) = S.R.transpose() * Tg.block<3, 3>(0, 0);
    T.block<3, 1>(0, 3) = S.R.transpose() * (Tg.block<3, 1>(0, 3) - S.t) / S.scale;
    const render::Camera& intr = ds.gt.test_camera;
    io::Image gt = load_at(ds.gt.test_images[t], ds.downsample, intr.width, intr.height);
    io::Image img = render_image(s, camera_from_c2w(intr, T));
    np.push_back(eval::psnr(intr.width, intr.height, img.data.data(), gt.data.data()));
    nq.push_back(eval::ssim(intr.width, intr.height, img.data.data(), gt.data.data()));
    if (o.nvs_pose_steps > 0) {
      Eigen::Matrix4d Tr = refine_pose(s, intr, T, gt, o.nvs_pose_steps, o.nvs_pose_lr);
      img = render_image(s, camera_from_c2w(intr, Tr));
      rp.push_back(eval::psnr(intr.width, intr.height, img.data.data(), gt.data.data()));
      rq.push_back(eval::ssim(intr.width, intr.height, img.data.data(), gt.data.data()));
    }
    if (!o.novel_dir.empty()) io::write_image(o.novel_dir / ds.gt.test_names[t], img);
    m.novel_per_image.push_back(
        {ds.gt.test_names[t], rp.empty() ? np.back() : rp.back(), rq.empty() ? nq.back() : rq.back()});
  }
  m.novel_psnr = mean(np), m.novel_ssim = mean(nq);
  if (!rp.empty()) m.novel_psnr_refined = mean(rp), m.novel_ssim_refined = mean(rq);
  return m;
}

}  // namespace prism3d::train
