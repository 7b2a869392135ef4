#include "core/train/training_session.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "session_test_util.hpp"

namespace fs = std::filesystem;
using namespace prism3d::train;

namespace {

double mean_loss(const TrainingSession& s, int first, int last) {
  double sum = 0;
  for (int i = first; i < last; ++i) sum += s.history()[i].loss;
  return sum / (last - first);
}

TEST(TrainingSession, LossDecreasesOnABlurryScene) {
  TrainingSession s(fixtures::tiny_config(), fixtures::make_tiny_dataset());
  for (int i = 0; i < 60; ++i) s.run_iteration();
  EXPECT_EQ(s.iteration(), 60);
  // 60 iterations at the default (3DGS) learning rates: a steady, not a dramatic, improvement.
  EXPECT_LT(mean_loss(s, 50, 60), 0.9 * mean_loss(s, 0, 10));
  EXPECT_GT(s.history()[59].psnr_blur, s.history()[0].psnr_blur + 1.0);
  EXPECT_EQ(s.nan_steps_skipped(), 0);
}

// --max-gaussians bounds the initial model and every later step, and the session says when.
TEST(TrainingSession, MaxGaussiansIsAHardCeiling) {
  const std::size_t n0 = TrainingSession(fixtures::tiny_config(), fixtures::make_tiny_dataset()).gaussians().size();
  ASSERT_GE(n0, 4u);
  for (Densify densify : {Densify::kMcmc, Densify::kAdc}) {
    SCOPED_TRACE(to_string(densify));
    auto cfg = fixtures::tiny_config();
    cfg.densify = densify;
    cfg.iterations = 40;
    cfg.max_gaussians = static_cast<int>(n0 / 2);
    TrainingSession s(cfg, fixtures::make_tiny_dataset());
    EXPECT_LE(s.gaussians().size(), n0 / 2);
    for (int i = 0; i < 40; ++i) {
      s.run_iteration();
      ASSERT_LE(s.gaussians().size(), n0 / 2) << "iteration " << i;
    }
    if (densify == Densify::kMcmc) {
      EXPECT_GE(s.gaussian_ceiling_iteration(), 1);
    }
  }
}

TEST(TrainingSession, ResumeIsBitForBit) {
  auto cfg = fixtures::tiny_config();
  cfg.iterations = 24;
  TrainingSession straight(cfg, fixtures::make_tiny_dataset());
  for (int i = 0; i < 24; ++i) straight.run_iteration();

  fs::path dir = fs::temp_directory_path() / ("prism3d_resume_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    TrainingSession first(cfg, fixtures::make_tiny_dataset());
    for (int i = 0; i < 12; ++i) first.run_iteration();
    first.save_checkpoint(dir / "checkpoint.p3d");
  }
  TrainingSession resumed(cfg, fixtures::make_tiny_dataset());
  resumed.load_checkpoint(dir / "checkpoint.p3d");
  EXPECT_EQ(resumed.iteration(), 12);
  for (int i = 0; i < 12; ++i) resumed.run_iteration();
  EXPECT_EQ(resumed.gaussians().means, straight.gaussians().means);
  EXPECT_EQ(resumed.gaussians().opacity_logits, straight.gaussians().opacity_logits);
  EXPECT_EQ(resumed.gaussians().sh0, straight.gaussians().sh0);
  for (size_t k = 0; k < straight.trajectories().size(); ++k)
    EXPECT_EQ(resumed.trajectories()[k]->params(), straight.trajectories()[k]->params());
  fs::remove_all(dir);
}

TEST(TrainingSession, NonFiniteStepsAreSkippedAndUndone) {
  auto ds = fixtures::make_tiny_dataset(1);
  ds.views[0].image.data[10] = std::nanf("");
  TrainingSession s(fixtures::tiny_config(), std::move(ds));
  auto before = s.gaussians().means;
  auto st = s.run_iteration();
  EXPECT_TRUE(st.skipped_nonfinite);
  EXPECT_EQ(s.nan_steps_skipped(), 1);
  EXPECT_EQ(s.gaussians().means, before);
}

TEST(TrainingSession, EditsDeleteAndCrop) {
  TrainingSession s(fixtures::tiny_config(), fixtures::make_tiny_dataset());
  const size_t n = s.gaussians().size();
  s.delete_gaussians({0, 1, 2});
  EXPECT_EQ(s.gaussians().size(), n - 3);
  s.crop_gaussians(Eigen::Vector3f(-10, -10, -10), Eigen::Vector3f(0, 10, 10));
  for (size_t i = 0; i < s.gaussians().size(); ++i) EXPECT_LE(s.gaussians().means[3 * i], 0.0f);
  s.run_iteration();  // optimiser state stays aligned with the edited scene
  EXPECT_EQ(s.iteration(), 1);
}

TEST(TrainingSession, EveryTrajectoryKindTrains) {
  using prism3d::math::TrajectoryKind;
  for (TrajectoryKind kind :
       {TrajectoryKind::kStatic, TrajectoryKind::kLinear, TrajectoryKind::kSpline, TrajectoryKind::kBezier}) {
    auto cfg = fixtures::tiny_config();
    cfg.traj = kind;
    TrainingSession s(cfg, fixtures::make_tiny_dataset(2));
    for (int i = 0; i < 4; ++i) s.run_iteration();
    EXPECT_EQ(s.nan_steps_skipped(), 0) << to_string(kind);
  }
}

TEST(TrainingSession, AdcAblationTrains) {
  auto cfg = fixtures::tiny_config();
  cfg.densify = Densify::kAdc;
  TrainingSession s(cfg, fixtures::make_tiny_dataset(2));
  for (int i = 0; i < 6; ++i) s.run_iteration();
  EXPECT_EQ(s.nan_steps_skipped(), 0);
}

}  // namespace
