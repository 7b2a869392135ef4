// TrainingSession: edits, snapshots and checkpoints (everything but the iteration itself).
#include <algorithm>
#include <sstream>

#include "core/common/error.hpp"
#include "core/math/se3.hpp"
#include "core/render/gaussian_rows.hpp"
#include "core/train/checkpoint.hpp"
#include "core/train/training_session.hpp"

namespace prism3d::train {

namespace {

const char* kGroupNames[kGaussianParamCount] = {"means", "quats", "log_scales", "opacity_logits", "sh0", "sh_rest"};

std::vector<float>* gaussian_array(render::Gaussians& g, int i) {
  std::vector<float>* a[kGaussianParamCount] = {&g.means,          &g.quats, &g.log_scales,
                                                &g.opacity_logits, &g.sh0,   &g.sh_rest};
  return a[i];
}

// One set of Gaussians under `prefix` (the model: "gaussians/", an undo batch: "undo/K/"): the
// parameter arrays, and the ids when the set tracks them.
void put_gaussians(CheckpointArchive& a, const std::string& prefix, const render::Gaussians& g) {
  auto& gm = const_cast<render::Gaussians&>(g);
  for (int i = 0; i < kGaussianParamCount; ++i) a.f32[prefix + kGroupNames[i]] = *gaussian_array(gm, i);
  if (g.has_ids()) {
    a.i64[prefix + "ids"].assign(g.ids.begin(), g.ids.end());
    a.i64[prefix + "next_id"] = {static_cast<std::int64_t>(g.next_id)};
  }
}

render::Gaussians get_gaussians(const CheckpointArchive& a, const std::string& prefix,
                                const std::filesystem::path& path) {
  auto fail = [&](const std::string& what) { throw Error(path.string() + ": entry " + prefix + what); };
  const size_t n = a.get_f32(prefix + "opacity_logits").size();
  render::Gaussians g;
  g.resize(n);
  for (int i = 0; i < kGaussianParamCount; ++i) {
    const auto& v = a.get_f32(prefix + kGroupNames[i]);
    if (v.size() != gaussian_array(g, i)->size()) fail(std::string(kGroupNames[i]) + " has the wrong size");
    *gaussian_array(g, i) = v;
  }
  // Checkpoints written before Gaussians had ids have no such entry: the caller numbers them.
  const auto ids = a.i64.find(prefix + "ids");
  if (ids == a.i64.end()) return g;
  const auto next = a.i64.find(prefix + "next_id");
  if (ids->second.size() != n) fail("ids has the wrong size");
  if (next == a.i64.end() || next->second.size() != 1) fail("next_id is missing or has the wrong size");
  for (std::int64_t id : ids->second)
    if (id < 0) fail("ids holds a negative id");
  g.ids.assign(ids->second.begin(), ids->second.end());
  g.next_id = static_cast<std::uint64_t>(next->second[0]);
  std::vector<std::uint64_t> sorted = g.ids;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) fail("ids names a Gaussian twice");
  if (!sorted.empty() && sorted.back() >= g.next_id) fail("ids holds an id at or above next_id");
  return g;
}

}  // namespace

void TrainingSession::delete_gaussians(const std::vector<std::uint64_t>& ids) {
  delete_rows(render::rows_with_ids(gaussians_, ids));
}

void TrainingSession::delete_rows(const std::vector<std::uint8_t>& mask) {
  if (std::find(mask.begin(), mask.end(), std::uint8_t(1)) == mask.end()) return;
  deleted_.push_back(take_gaussian_rows(gaussians_, mask));
  if (deleted_.size() > kUndoDepth) deleted_.erase(deleted_.begin());
  adam_->remove_rows(mask);
  strategy_->reset_state(gaussians_.size());
  ++gaussians_version_;
}

std::size_t TrainingSession::undo_delete() {
  if (deleted_.empty()) return 0;
  const render::Gaussians back = std::move(deleted_.back());
  deleted_.pop_back();
  append_gaussians(gaussians_, back);  // with their ids: the same Gaussians come back
  adam_->append_rows(back.size());
  strategy_->reset_state(gaussians_.size());
  ++gaussians_version_;
  return back.size();
}

void TrainingSession::crop_gaussians(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  std::vector<std::uint8_t> outside(gaussians_.size(), 0);
  for (size_t i = 0; i < gaussians_.size(); ++i) {
    Eigen::Vector3f p(gaussians_.means[3 * i], gaussians_.means[3 * i + 1], gaussians_.means[3 * i + 2]);
    outside[i] = (p.array() < lo.array()).any() || (p.array() > hi.array()).any();
  }
  delete_rows(outside);
}

void TrainingSession::reset_trajectory(int image) {
  if (image < 0 || static_cast<size_t>(image) >= trajectories_.size()) return;
  std::mt19937 r(static_cast<std::uint32_t>(image + 1));
  trajectories_[image]->init_random(r, 1e-5);
  traj_adam_[image].reset_all();
}

void TrainingSession::reset_gaussians(render::Gaussians g, int iteration) {
  gaussians_ = std::move(g);
  deleted_.clear();  // the undo stack held Gaussians of the model that was replaced
  init_common();
  iteration_ = std::clamp(iteration, 0, config_.iterations);
  ++gaussians_version_;
}

void TrainingSession::set_parameter(const std::string& name, double value) {
  const auto* option = find_live_option(train_options(), name);
  if (!option) throw Error("unknown trainer parameter '" + name + "' (" + live_option_names(train_options()) + ")");
  option->live(config_, value, LiveContext{iteration_});
}

std::shared_ptr<Snapshot> TrainingSession::make_snapshot(TrainerState state, bool include_gaussians) const {
  auto s = std::make_shared<Snapshot>();
  s->state = state;
  s->iteration = iteration_;
  s->total_iterations = config_.iterations;
  s->nan_steps_skipped = nan_skipped_;
  s->gaussian_ceiling_iteration = ceiling_iteration_;
  s->sh_degree = active_sh_degree();
  s->gaussians_version = gaussians_version_;
  s->undo_depth = static_cast<int>(deleted_.size());
  s->settings.iterations = config_.iterations;
  s->settings.virtual_views = config_.virtual_views;
  s->settings.control_points = config_.control_points;
  s->settings.sh_degree = config_.sh_degree;
  s->settings.pose_lr = config_.pose_lr;
  s->settings.traj = config_.traj;
  s->settings.densify = config_.densify;
  if (include_gaussians) s->gaussians = std::make_shared<const render::Gaussians>(gaussians_);
  double rate = iteration_ > 0 ? iteration_ / std::max(1e-9, seconds_) : 0;
  s->eta_seconds = rate > 0 ? (config_.iterations - iteration_) / rate : 0;
  for (size_t i = 0; i < dataset_.points.size(); ++i) {
    s->sfm_points.push_back(dataset_.points[i].cast<float>());
    s->sfm_colors.emplace_back(dataset_.colors[i][0], dataset_.colors[i][1], dataset_.colors[i][2]);
  }
  for (size_t k = 0; k < trajectories_.size(); ++k) {
    ImageTrajectory t;
    t.name = dataset_.views[k].name;
    t.virtual_poses = trajectories_[k]->poses(config_.virtual_views);
    t.init_pose = trajectories_[k]->reference_pose();
    const auto& p = trajectories_[k]->params();
    for (size_t j = 0; j + 6 <= p.size(); j += 6) {
      math::Vector6d xi;
      for (int d = 0; d < 6; ++d) xi[d] = p[j + d];
      t.knots.push_back(t.init_pose * math::se3_exp<double>(xi));
    }
    if (k < dataset_.gt.subframes.size())
      for (const auto& [u, T] : dataset_.gt.subframes[k]) t.gt_subframes.push_back(T);
    t.last_loss = image_loss_[k];
    s->trajectories.push_back(std::move(t));
  }
  s->intrinsics = dataset_.camera;
  s->history = history_;
  return s;
}

void TrainingSession::save_checkpoint(const std::filesystem::path& path) const {
  CheckpointArchive a;
  put_gaussians(a, "gaussians/", gaussians_);
  for (int i = 0; i < kGaussianParamCount; ++i) {
    const AdamGroup& grp = adam_->group(static_cast<GaussianParam>(i));
    a.f32[std::string("adam/") + kGroupNames[i] + "/m"].assign(grp.first_moment().begin(), grp.first_moment().end());
    a.f32[std::string("adam/") + kGroupNames[i] + "/v"].assign(grp.second_moment().begin(), grp.second_moment().end());
    a.i64[std::string("adam/") + kGroupNames[i] + "/step"] = {grp.step_count()};
  }
  // The undo stack, so that a delete made before a checkpoint can still be undone after resume.
  a.i64["undo/count"] = {static_cast<std::int64_t>(deleted_.size())};
  for (size_t k = 0; k < deleted_.size(); ++k) put_gaussians(a, "undo/" + std::to_string(k) + "/", deleted_[k]);
  for (size_t k = 0; k < trajectories_.size(); ++k) {
    const std::string key = "traj/" + std::to_string(k);
    a.f64[key + "/params"] = trajectories_[k]->params();
    a.f32[key + "/m"].assign(traj_adam_[k].first_moment().begin(), traj_adam_[k].first_moment().end());
    a.f32[key + "/v"].assign(traj_adam_[k].second_moment().begin(), traj_adam_[k].second_moment().end());
    a.i64[key + "/step"] = {traj_adam_[k].step_count()};
  }
  std::vector<float> hist;
  for (const auto& h : history_) {
    hist.insert(hist.end(), {static_cast<float>(h.iteration), h.loss, h.psnr_blur, static_cast<float>(h.gaussians),
                             static_cast<float>(h.seconds), h.iters_per_second});
  }
  a.f32["history"] = hist;
  a.f32["image_loss"] = image_loss_;
  a.i64["state"] = {iteration_, nan_skipped_, static_cast<std::int64_t>(trajectories_.size()),
                    static_cast<std::int64_t>(order_.size())};
  a.i64["order"].assign(order_.begin(), order_.end());
  a.f64["seconds"] = {seconds_};
  a.bytes["rng"] = rng_.save_state();
  a.bytes["traj_kind"] = to_string(config_.traj);
  a.bytes["densify"] = to_string(config_.densify);
  write_checkpoint(path, a);
}

render::Gaussians checkpoint_gaussians(const CheckpointArchive& a, const std::filesystem::path& path) {
  return get_gaussians(a, "gaussians/", path);
}

void TrainingSession::load_undo_stack(const CheckpointArchive& a, const std::filesystem::path& path) {
  auto fail = [&](const std::string& what) { throw Error(path.string() + ": " + what); };
  deleted_.clear();
  const auto count = a.i64.find("undo/count");
  if (count == a.i64.end()) return;  // written before the undo stack was kept
  if (count->second.size() != 1 || count->second[0] < 0 || count->second[0] > std::int64_t(kUndoDepth))
    fail("entry undo/count is not in [0, " + std::to_string(kUndoDepth) + "]");
  if (count->second[0] > 0 && !gaussians_.has_ids() && gaussians_.size() > 0)
    fail("holds an undo stack but no Gaussian ids");
  std::vector<std::uint64_t> all = gaussians_.ids;
  for (std::int64_t k = 0; k < count->second[0]; ++k) {
    const std::string prefix = "undo/" + std::to_string(k) + "/";
    deleted_.push_back(get_gaussians(a, prefix, path));
    if (!deleted_.back().has_ids() && deleted_.back().size() > 0) fail("entry " + prefix + "ids is missing");
    all.insert(all.end(), deleted_.back().ids.begin(), deleted_.back().ids.end());
  }
  std::sort(all.begin(), all.end());
  if (std::adjacent_find(all.begin(), all.end()) != all.end())
    fail("the undo stack names Gaussians that also exist elsewhere (repeated ids)");
  if (!all.empty() && all.back() >= gaussians_.next_id) {
    if (gaussians_.size() > 0) fail("the undo stack holds ids at or above gaussians/next_id");
    gaussians_.next_id = all.back() + 1;  // every Gaussian deleted: only the stack knows the ids
  }
}

void TrainingSession::load_checkpoint(const std::filesystem::path& path) {
  CheckpointArchive a = read_checkpoint(path);
  auto fail = [&](const std::string& what) { throw Error(path.string() + ": " + what); };
  if (a.get_bytes("traj_kind") != to_string(config_.traj) || a.get_bytes("densify") != to_string(config_.densify))
    fail("was written with --traj " + a.get_bytes("traj_kind") + " --densify " + a.get_bytes("densify") +
         "; resume with the same settings");
  const auto& state = a.get_i64("state");
  if (state.size() != 4) fail("entry 'state' has the wrong size");
  if (static_cast<size_t>(state[2]) != trajectories_.size())
    fail("holds " + std::to_string(state[2]) + " trajectories but the scene has " +
         std::to_string(trajectories_.size()) + " training images");
  gaussians_ = checkpoint_gaussians(a, path);
  load_undo_stack(a, path);
  init_common();
  for (int i = 0; i < kGaussianParamCount; ++i) {
    const std::string key = std::string("adam/") + kGroupNames[i];
    adam_->group(static_cast<GaussianParam>(i))
        .set_state(a.get_i64(key + "/step").at(0), a.get_f32(key + "/m"), a.get_f32(key + "/v"));
  }
  for (size_t k = 0; k < trajectories_.size(); ++k) {
    const std::string key = "traj/" + std::to_string(k);
    const auto& p = a.get_f64(key + "/params");
    if (p.size() != trajectories_[k]->params().size()) fail(key + " has the wrong number of parameters");
    trajectories_[k]->params() = p;
    traj_adam_[k].set_state(a.get_i64(key + "/step").at(0), a.get_f32(key + "/m"), a.get_f32(key + "/v"));
  }
  const auto& hist = a.get_f32("history");
  history_.clear();
  for (size_t i = 0; i + 6 <= hist.size(); i += 6)
    history_.push_back(LossPoint{static_cast<int>(hist[i]), hist[i + 1], hist[i + 2], static_cast<int>(hist[i + 3]),
                                 hist[i + 4], hist[i + 5]});
  image_loss_ = a.get_f32("image_loss");
  image_loss_.resize(trajectories_.size());
  iteration_ = static_cast<int>(state[0]);
  nan_skipped_ = static_cast<int>(state[1]);
  const auto& order = a.get_i64("order");
  order_.assign(order.begin(), order.end());
  seconds_ = a.get_f64("seconds").at(0);
  if (!rng_.load_state(a.get_bytes("rng"))) fail("entry 'rng' is not a valid generator state");
  ++gaussians_version_;
}

}  // namespace prism3d::train
