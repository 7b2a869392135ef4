#include "core/train/training_session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "core/common/error.hpp"
#include "core/eval/image_metrics.hpp"
#include "core/render/gaussian_rows.hpp"
#include "core/render/rasterizer_factory.hpp"
#include "core/train/blur_model.hpp"
#include "core/train/event_loss.hpp"
#include "core/train/init_gaussians.hpp"
#include "core/train/lr_schedule.hpp"
#include "core/train/strategy_factory.hpp"

namespace prism3d::train {
namespace {

constexpr double kFinalLrFactor = 0.01;  // means and pose lr decay x0.01 over the run

// A branch-free pass over every value (x - x is NaN exactly for NaN and Inf), on all threads:
// the answer does not depend on how the array is split.
bool all_finite(const std::vector<float>& v) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(v.size());
  const float* p = v.data();
  int bad = 0;
#pragma omp parallel for reduction(| : bad) schedule(static) if (n > (1 << 16))
  for (std::ptrdiff_t i = 0; i < n; ++i) bad |= !((p[i] - p[i]) == 0.0f);
  return bad == 0;
}

// Gaussians::set_zero on all threads (the gradient buffer is 59 floats a Gaussian).
void zero_grads(render::GaussianGrads& g) {
  for (auto* v : {&g.means, &g.quats, &g.log_scales, &g.opacity_logits, &g.sh0, &g.sh_rest}) {
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(v->size());
    float* p = v->data();
#pragma omp parallel for schedule(static) if (n > (1 << 16))
    for (std::ptrdiff_t i = 0; i < n; ++i) p[i] = 0.0f;
  }
}

bool grads_finite(const render::GaussianGrads& g) {
  return all_finite(g.means) && all_finite(g.quats) && all_finite(g.log_scales) && all_finite(g.opacity_logits) &&
         all_finite(g.sh0) && all_finite(g.sh_rest);
}

// Keeps `cap` of the initial points, chosen uniformly: MCMC never prunes, so an initial cloud
// above cap_max would otherwise exceed the cap for the whole run (gsplat issue #516).
void subsample_points(std::vector<Eigen::Vector3d>& pts, std::vector<std::array<std::uint8_t, 3>>& rgb, size_t cap,
                      Rng& rng) {
  if (pts.size() <= cap) return;
  std::vector<size_t> idx(pts.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  for (size_t i = 0; i < cap; ++i) std::swap(idx[i], idx[i + rng.next_u64() % (idx.size() - i)]);
  idx.resize(cap);
  std::sort(idx.begin(), idx.end());
  std::vector<Eigen::Vector3d> p2;
  std::vector<std::array<std::uint8_t, 3>> c2;
  for (size_t i : idx) {
    p2.push_back(pts[i]);
    c2.push_back(rgb[i]);
  }
  pts.swap(p2);
  rgb.swap(c2);
}

std::filesystem::path resumed_model_dir(const TrainConfig& c) {
  // --events: the model the app initialized from the EDI images replaces running `init` here.
  if (c.resume.empty()) return c.init_model.empty() ? std::filesystem::path() : std::filesystem::path(c.init_model);
  std::filesystem::path p = std::filesystem::path(c.resume) / "sparse";
  return std::filesystem::is_directory(p) ? p : std::filesystem::path();
}

}  // namespace

TrainingSession::TrainingSession(TrainConfig config)
    : TrainingSession(config, load_train_dataset(config, resumed_model_dir(config))) {}

TrainingSession::TrainingSession(TrainConfig config, TrainDataset dataset)
    : config_(std::move(config)), dataset_(std::move(dataset)), rng_(config_.seed) {
  if (config_.iterations < 0) throw Error("--iters must be >= 0");
  if (config_.virtual_views < 1) throw Error("--virtual-views must be >= 1");
  if (config_.sh_degree < 0 || config_.sh_degree > 3) throw Error("--sh-degree must be 0..3");
  bg_mode_ = config_.bg;
  std::vector<Eigen::Vector3d> centres;
  for (const auto& v : dataset_.views) centres.push_back(v.T_wc_init.block<3, 1>(0, 3));
  scene_scale_ = scene_scale(centres);
  if (!(scene_scale_ > 1e-9)) scene_scale_ = 1.0;
  init_fresh();
  if (config_.event_loss) {
    if (!(config_.event_c > 0)) config_.event_c = dataset_.edi_median_c;  // the median EDI estimate, if made
    if (!(config_.event_c > 0)) throw Error("--event-loss needs a contrast threshold > 0 (config event_c)");
    std::vector<std::string> names;
    for (const auto& v : dataset_.views) names.push_back(v.name);
    event_targets_ = load_event_targets(dataset_.scene, names, config_.virtual_views - 1, dataset_.camera.width,
                                        dataset_.camera.height);
  }
  if (!config_.resume.empty()) load_checkpoint(std::filesystem::path(config_.resume) / "checkpoint.p3d");
}

TrainingSession::~TrainingSession() = default;

void TrainingSession::init_fresh() {
  strategy_ = make_strategy(config_, growth_ceiling());
  const InitOptions io = strategy_->initial_gaussians();
  auto pts = dataset_.points;
  auto rgb = dataset_.colors;
  subsample_points(pts, rgb, growth_ceiling(), rng_);
  top_up_points(pts, rgb, std::min<std::size_t>(std::size_t(std::max(0, config_.min_init_points)), growth_ceiling()),
                rng_);
  if (pts.empty()) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& v : dataset_.views) centre += v.T_wc_init.block<3, 1>(0, 3);
    centre /= static_cast<double>(dataset_.views.size());
    size_t n = std::min<size_t>(100000, growth_ceiling());
    gaussians_ = random_gaussians(n, centre, 3.0 * scene_scale_, rng_, io);
  } else {
    gaussians_ = gaussians_from_points(pts, rgb, io);
  }
  trajectories_.clear();
  std::mt19937 traj_rng(static_cast<std::uint32_t>(config_.seed * 2654435761u + 17));
  for (const auto& v : dataset_.views) {
    auto t = math::make_trajectory(config_.traj, config_.control_points, v.T_wc_init, config_.recentre);
    t->init_random(traj_rng, 1e-5);
    trajectories_.push_back(std::move(t));
  }
  init_common();
}

void TrainingSession::init_common() {
  if (!gaussians_.has_ids()) render::assign_gaussian_ids(gaussians_);
  adam_ = std::make_unique<GaussianAdam>(gaussians_.size(), GaussianLearningRates{}, static_cast<float>(scene_scale_));
  traj_adam_.clear();
  for (const auto& t : trajectories_) {
    AdamConfig c;
    c.lr = static_cast<float>(config_.pose_lr);
    c.eps = 1e-15f;
    traj_adam_.emplace_back(6, c);
    traj_adam_.back().resize_rows(t->num_params() / 6);
  }
  strategy_->reset_state(gaussians_.size());
  rasterizer_ = render::make_rasterizer(config_.backend, config_.threads);
  image_loss_.assign(dataset_.views.size(), 0.0f);
}

int TrainingSession::active_sh_degree() const { return std::min(iteration_ / 1000, config_.sh_degree); }

void TrainingSession::update_learning_rates() {
  const int T = std::max(1, config_.iterations);
  ExponentialLr means{1.6e-4 * scene_scale_, kFinalLrFactor, T};
  adam_->set_lr(GaussianParam::kMeans, static_cast<float>(means.at(iteration_)));
  ExponentialLr pose{config_.pose_lr, kFinalLrFactor, T};
  for (auto& a : traj_adam_) a.set_lr(static_cast<float>(pose.at(iteration_)));
}

render::Camera TrainingSession::view_camera(int image, double u) const {
  return camera_from_c2w(dataset_.camera, trajectories_.at(image)->pose(u));
}

std::vector<render::Camera> TrainingSession::virtual_cameras(int image) const {
  std::vector<render::Camera> cams;
  for (const auto& T : trajectories_.at(image)->poses(config_.virtual_views))
    cams.push_back(camera_from_c2w(dataset_.camera, T));
  return cams;
}

void TrainingSession::step_trajectory(int image, const std::vector<double>& grad) {
  auto& params = trajectories_[image]->params();
  if (params.empty()) return;
  std::vector<float> p(params.begin(), params.end());
  std::vector<float> gr(grad.begin(), grad.end());
  traj_adam_[image].step(p, gr);
  for (size_t i = 0; i < params.size(); ++i) params[i] = p[i];
  // Blur fixes which poses an exposure visits, not their order: a free curve opening from a
  // single pose tends to fold (out and back), which puts u = ½ at one end of the motion and
  // the deblurred render off the exposure's centre (tests/core/train/trajectory_recovery_test).
  if (iteration_ < static_cast<int>(config_.straight_warmup * config_.iterations))
    trajectories_[image]->project_to_straight_motion();
}

IterationStats TrainingSession::run_iteration() {
  auto t0 = std::chrono::steady_clock::now();
  StageClock clock;
  IterationStats st;
  StageTimes& tm = st.times;
  st.iteration = iteration_;
  const int n_images = static_cast<int>(dataset_.views.size());
  if (iteration_ % n_images == 0 || order_.size() != static_cast<size_t>(n_images)) {
    order_.resize(n_images);
    for (int i = 0; i < n_images; ++i) order_[i] = i;
    for (int i = n_images - 1; i > 0; --i) std::swap(order_[i], order_[rng_.next_u64() % (i + 1)]);
  }
  const int k = order_[iteration_ % n_images];
  st.image = k;
  update_learning_rates();

  render::RenderOptions opt;
  opt.sh_degree = active_sh_degree();
  opt.background = training_background(bg_mode_, rng_);
  const auto cams = virtual_cameras(k);
  const TrainView& view = dataset_.views[k];
  clock.lap(tm.trajectory);
  BlurRender& fwd = fwd_;
  rasterizer_->forward_batch_into(gaussians_, cams, opt, fwd.views);
  clock.lap(tm.forward);
  average_views(fwd);
  clock.lap(tm.blur_mean);
  PhotometricLossResult& loss = loss_out_;
  loss_.compute_into(fwd.width, fwd.height, fwd.blurred.data(), view.image.data.data(), loss);
  clock.lap(tm.loss);
  grads_.resize(gaussians_.size());
  zero_grads(grads_);
  clock.lap(tm.checks);
  double total = loss.value;
  total += strategy_->add_regularisers(gaussians_, grads_);
  clock.lap(tm.regularisers);
  render::ScreenStats* stats = strategy_->screen_stats();
  std::vector<std::vector<float>> event_grads;
  if (!event_targets_.empty()) {  // --event-loss (PRISM3D-E ablation)
    std::vector<const float*> renders;
    for (const auto& v : fwd.views) renders.push_back(v.color.data());
    EventLossOptions eo;
    eo.c = config_.event_c;
    eo.weight = config_.event_weight;
    EventLossResult el = event_loss(renders, fwd.width, fwd.height, event_targets_[k], eo);
    total += el.value;
    event_grads = std::move(el.d_renders);
  }
  clock.lap(tm.event_loss);
  // A strategy that reads screen statistics (ADC) needs every view's backward; MCMC does not.
  std::vector<float> view_weights;
  if (config_.backward_views > 0 && config_.backward_views < config_.virtual_views && stats == nullptr)
    view_weights = stratified_view_weights(config_.virtual_views, config_.backward_views,
                                           [this](int m) { return static_cast<int>(rng_.next_u64() % unsigned(m)); });
  BlurBackward bb = backward_blurred(*rasterizer_, gaussians_, cams, opt, fwd, loss.d_image, grads_, stats, event_grads,
                                     view_weights);
  clock.lap(tm.backward);
  std::vector<math::Vector6d> deps;
  for (const auto& d : bb.d_pose) deps.push_back(math::world_to_camera_left_to_c2w_right(d));
  const auto us = math::Trajectory::sample_times(config_.virtual_views);
  std::vector<double> tgrad = trajectories_[k]->backward(us, deps);
  clock.lap(tm.trajectory);

  bool finite = std::isfinite(total) && grads_finite(grads_);
  for (double x : tgrad) finite = finite && std::isfinite(x);
  st.loss = total;
  st.psnr_blur = eval::psnr(fwd.width, fwd.height, fwd.blurred.data(), view.image.data.data());
  clock.lap(tm.checks);
  if (!finite) {
    // Nothing was applied yet: dropping the gradients undoes the step entirely.
    ++nan_skipped_;
    st.skipped_nonfinite = true;
  } else {
    adam_->step(gaussians_, grads_);
    clock.lap(tm.adam);
    step_trajectory(k, tgrad);
    clock.lap(tm.trajectory);
    StrategyContext ctx;
    ctx.means_lr = adam_->lr(GaussianParam::kMeans);
    ctx.scene_scale = static_cast<float>(scene_scale_);
    ctx.total_iterations = config_.iterations;
    ctx.rng = &rng_;
    ctx.virtual_views = config_.virtual_views;
    ctx.image_width = fwd.width;
    ctx.image_height = fwd.height;
    st.strategy = strategy_->step(iteration_, gaussians_, *adam_, ctx);
    // Edits name ids: a strategy that moved rows around the row operations would break them.
    if (!gaussians_.has_ids() && gaussians_.size() > 0)
      throw std::logic_error("densification strategy '" + strategy_->name() + "' lost the Gaussian ids");
    clock.lap(tm.strategy);
    if (ceiling_iteration_ < 0 && config_.max_gaussians > 0 &&
        (st.strategy.capped || gaussians_.size() >= std::size_t(config_.max_gaussians)))
      ceiling_iteration_ = iteration_ + 1;
    ++gaussians_version_;
  }
  image_loss_[k] = static_cast<float>(loss.value);
  ++iteration_;
  tm.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  seconds_ += tm.total;
  LossPoint lp;
  lp.iteration = iteration_;
  lp.loss = static_cast<float>(total);
  lp.psnr_blur = static_cast<float>(st.psnr_blur);
  lp.gaussians = static_cast<int>(gaussians_.size());
  lp.seconds = seconds_;
  lp.iters_per_second = static_cast<float>(iteration_ / std::max(1e-9, seconds_));
  history_.push_back(lp);
  return st;
}

}  // namespace prism3d::train
