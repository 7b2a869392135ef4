// Edits while training name Gaussians by id (render::Gaussians::ids), not by row: a selection
// made on a snapshot deletes exactly the selected Gaussians that still exist after MCMC
// relocated copies of live Gaussians into the selected (dead) rows, or ADC cloned, split and
// pruned (which moves every later row); and the undo stack survives a checkpoint and resume.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>

#include "core/render/gaussian_rows.hpp"
#include "core/train/strategy.hpp"
#include "core/train/training_session.hpp"
#include "session_test_util.hpp"

namespace fs = std::filesystem;
using namespace prism3d;
using namespace prism3d::train;

namespace {

constexpr float kDead = 0.005f;  // MCMC's min_opacity and ADC's prune_opacity

// Row r of g as one vector (every parameter), to compare Gaussians across row moves.
std::vector<float> row(const render::Gaussians& g, std::size_t r) {
  const std::size_t rest = std::size_t(render::kShRestCoeffs) * 3;
  std::vector<float> v;
  v.insert(v.end(), g.means.begin() + 3 * r, g.means.begin() + 3 * r + 3);
  v.insert(v.end(), g.quats.begin() + 4 * r, g.quats.begin() + 4 * r + 4);
  v.insert(v.end(), g.log_scales.begin() + 3 * r, g.log_scales.begin() + 3 * r + 3);
  v.push_back(g.opacity_logits[r]);
  v.insert(v.end(), g.sh0.begin() + 3 * r, g.sh0.begin() + 3 * r + 3);
  v.insert(v.end(), g.sh_rest.begin() + rest * r, g.sh_rest.begin() + rest * (r + 1));
  return v;
}

std::map<std::uint64_t, std::vector<float>> by_id(const render::Gaussians& g) {
  EXPECT_TRUE(g.has_ids());
  std::map<std::uint64_t, std::vector<float>> m;
  for (std::size_t r = 0; r < g.size(); ++r) EXPECT_TRUE(m.emplace(g.ids[r], row(g, r)).second) << "id repeated";
  return m;
}

// A session whose every third Gaussian is dead (opacity 0.001), restarted at `iteration`.
std::unique_ptr<TrainingSession> session_with_dead(Densify densify, int iterations, int iteration) {
  auto cfg = fixtures::tiny_config();
  cfg.densify = densify;
  cfg.iterations = iterations;
  auto s = std::make_unique<TrainingSession>(cfg, fixtures::make_tiny_dataset());
  render::Gaussians g = s->gaussians();
  for (std::size_t i = 0; i < g.size(); i += 3) g.opacity_logits[i] = logit(0.001f);
  s->reset_gaussians(std::move(g), iteration);
  return s;
}

// The user's selection on snapshot `snap`: every dead Gaussian and every fifth live one.
std::vector<std::uint8_t> select_dead_and_some_live(const render::Gaussians& snap) {
  std::vector<std::uint8_t> sel(snap.size(), 0);
  for (std::size_t i = 0; i < snap.size(); ++i) sel[i] = sigmoid(snap.opacity_logits[i]) <= kDead || i % 5 == 1;
  return sel;
}

// Deletes the selection made on `snap` from the session's current Gaussians, and checks that
// exactly the selected Gaussians that still exist went, every other one untouched.
void delete_and_check(TrainingSession& s, const render::Gaussians& snap, const std::vector<std::uint8_t>& sel) {
  const std::vector<std::uint64_t> ids = render::ids_of_rows(snap, sel);
  const auto before = by_id(s.gaussians());
  s.delete_gaussians(ids);
  const auto after = by_id(s.gaussians());
  std::size_t gone = 0;
  for (const auto& [id, params] : before) {
    const bool selected = std::binary_search(ids.begin(), ids.end(), id);
    const auto it = after.find(id);
    if (selected) {
      EXPECT_EQ(it, after.end()) << "selected Gaussian " << id << " was not deleted";
      ++gone;
    } else {
      ASSERT_NE(it, after.end()) << "Gaussian " << id << " was deleted but not selected";
      EXPECT_EQ(it->second, params) << "Gaussian " << id << " changed";
    }
  }
  EXPECT_EQ(after.size(), before.size() - gone);
}

TEST(EditIdentity, DeleteWhileMcmcRelocatesRemovesOnlyTheSelectedGaussians) {
  // 700 iterations: MCMC refines (relocates dead Gaussians, grows 5 %) at every 100th.
  auto session = session_with_dead(Densify::kMcmc, 700, 95);
  TrainingSession& s = *session;
  // As in the studio: the selection is made on a snapshot, the trainer runs on, and the delete
  // arrives after an iteration that relocated.
  render::Gaussians snap;
  IterationStats st;
  for (int k = 0; k < 300 && st.strategy.relocated == 0; ++k) {
    snap = s.gaussians();
    st = s.run_iteration();
  }
  ASSERT_GT(st.strategy.relocated, 0u) << "no relocation happened";
  const std::vector<std::uint8_t> sel = select_dead_and_some_live(snap);
  // Relocation copied live Gaussians into the dead rows: those rows now hold other Gaussians
  // (alive, new ids), which the delete must keep although the user selected their rows.
  std::size_t reused_rows = 0;
  for (std::size_t i = 0; i < snap.size(); ++i)
    if (sel[i] && sigmoid(snap.opacity_logits[i]) <= kDead) {
      ASSERT_LT(i, s.gaussians().size());
      EXPECT_NE(s.gaussians().ids[i], snap.ids[i]) << "row " << i << " was relocated but kept its id";
      reused_rows += sigmoid(s.gaussians().opacity_logits[i]) > kDead;
    }
  EXPECT_GT(reused_rows, 10u);
  const std::size_t n = s.gaussians().size();
  delete_and_check(s, snap, sel);
  // Only the selected live ones went (the dead ones were already relocated away).
  std::size_t live_selected = 0;
  for (std::size_t i = 0; i < snap.size(); ++i) live_selected += sel[i] && sigmoid(snap.opacity_logits[i]) > kDead;
  EXPECT_EQ(s.gaussians().size(), n - live_selected);
  s.run_iteration();  // the optimiser state stays aligned with the edited scene
}

TEST(EditIdentity, DeleteAfterAdcCloneSplitAndPruneRemovesOnlyTheSelectedGaussians) {
  auto session = session_with_dead(Densify::kAdc, 1000, 595);
  TrainingSession& s = *session;
  render::Gaussians snap;
  IterationStats st;
  for (int k = 0; k < 300 && st.strategy.pruned == 0; ++k) {
    snap = s.gaussians();
    st = s.run_iteration();
  }
  ASSERT_GT(st.strategy.pruned, 0u) << "no prune happened";
  delete_and_check(s, snap, select_dead_and_some_live(snap));
  s.run_iteration();
}

TEST(EditIdentity, UndoSurvivesACheckpointAndResume) {
  auto cfg = fixtures::tiny_config();
  cfg.iterations = 40;
  TrainingSession s(cfg, fixtures::make_tiny_dataset());
  for (int i = 0; i < 5; ++i) s.run_iteration();
  const auto all = by_id(s.gaussians());
  std::vector<std::uint8_t> sel(s.gaussians().size(), 0);
  for (std::size_t i = 0; i < sel.size(); i += 4) sel[i] = 1;
  const std::vector<std::uint64_t> first = render::ids_of_rows(s.gaussians(), sel);
  s.delete_gaussians(first);
  s.delete_gaussians({s.gaussians().ids[0]});
  ASSERT_EQ(s.undo_depth(), 2u);

  const fs::path dir = fs::temp_directory_path() / ("prism3d_undo_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  s.save_checkpoint(dir / "checkpoint.p3d");
  TrainingSession resumed(cfg, fixtures::make_tiny_dataset());
  resumed.load_checkpoint(dir / "checkpoint.p3d");
  fs::remove_all(dir);
  EXPECT_EQ(resumed.gaussians().ids, s.gaussians().ids);
  EXPECT_EQ(resumed.gaussians().next_id, s.gaussians().next_id);
  ASSERT_EQ(resumed.undo_depth(), 2u);
  EXPECT_EQ(resumed.undo_delete(), 1u);
  EXPECT_EQ(resumed.undo_delete(), first.size());
  // Every Gaussian is back, with its id and the parameters it had when it was deleted.
  EXPECT_EQ(by_id(resumed.gaussians()), all);
  // New Gaussians never take an id that was handed out before the checkpoint.
  render::Gaussians g = resumed.gaussians();
  const std::size_t src[] = {0};
  render::append_gaussian_rows(g, src);
  EXPECT_EQ(all.count(g.ids.back()), 0u);
  resumed.run_iteration();
}

}  // namespace
