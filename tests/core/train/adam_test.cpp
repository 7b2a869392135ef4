#include "core/train/adam.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/common/error.hpp"
#include "core/train/lr_schedule.hpp"

namespace prism3d::train {
namespace {

TEST(AdamGroup, TwoStepsMatchHandComputation) {
  AdamConfig c;
  c.lr = 0.1f;
  c.eps = 1e-8f;
  AdamGroup a(1, c);
  a.resize_rows(1);
  std::vector<float> p{1.0f};
  std::vector<float> g{0.5f};
  a.step(p, g);
  // m = 0.05, v = 2.5e-4; mhat = 0.5, vhat = 0.25: p = 1 - 0.1 * 0.5 / (0.5 + 1e-8).
  EXPECT_NEAR(p[0], 1.0 - 0.1 * 0.5 / (0.5 + 1e-8), 1e-7);
  g[0] = -1.0f;
  a.step(p, g);
  // The betas are floats: use their exact float values in the hand computation.
  const double b1 = 0.9f, b2 = 0.999f;
  const double m = b1 * (1 - b1) * 0.5 + (1 - b1) * -1.0;
  const double v = b2 * (1 - b2) * 0.25 + (1 - b2) * 1.0;
  const double mhat = m / (1 - b1 * b1), vhat = v / (1 - b2 * b2);
  EXPECT_NEAR(p[0], 1.0 - 0.1 * 0.5 / (0.5 + 1e-8) - 0.1 * mhat / (std::sqrt(vhat) + 1e-8), 1e-6);
  EXPECT_EQ(a.step_count(), 2);
  EXPECT_NEAR(a.first_moment()[0], m, 1e-6 * std::fabs(m));
  EXPECT_NEAR(a.second_moment()[0], v, 1e-6 * v);
}

TEST(AdamGroup, WeightDecayIsAddedToTheGradient) {
  AdamConfig c;
  c.lr = 0.01f;
  c.weight_decay = 0.5f;
  AdamGroup a(2, c);
  a.resize_rows(1);
  std::vector<float> p{2.0f, -1.0f}, g{0.0f, 0.0f};
  a.step(p, g);
  // g_eff = (1, -0.5): the first bias-corrected step moves each entry by lr against its sign.
  EXPECT_NEAR(p[0], 2.0f - 0.01f, 1e-6f);
  EXPECT_NEAR(p[1], -1.0f + 0.01f, 1e-6f);
}

TEST(AdamGroup, ConvergesOnAQuadratic) {
  AdamConfig c;
  c.lr = 0.05f;
  AdamGroup a(3, c);
  a.resize_rows(2);
  const std::vector<float> target{1.0f, -2.0f, 0.5f, 3.0f, 0.0f, -0.25f};
  const std::vector<float> curv{1.0f, 10.0f, 0.1f, 2.0f, 5.0f, 0.5f};
  std::vector<float> p(6, 0.0f), g(6);
  for (int it = 0; it < 3000; ++it) {
    for (int i = 0; i < 6; ++i) g[i] = 2 * curv[i] * (p[i] - target[i]);
    a.set_lr(0.05f * std::pow(0.01f, it / 3000.0f));
    a.step(p, g);
  }
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(p[i], target[i], 2e-3) << i;
}

TEST(AdamGroup, RowOperations) {
  AdamGroup a(2, AdamConfig{});
  a.resize_rows(4);
  std::vector<float> p(8, 0.0f), g{1, 2, 3, 4, 5, 6, 7, 8};
  a.step(p, g);
  auto m = [&](std::size_t r, int k) { return a.first_moment()[r * 2 + k]; };
  EXPECT_FLOAT_EQ(m(2, 1), 0.6f);
  const std::size_t reset[] = {1};
  a.reset_rows(reset);
  EXPECT_EQ(m(1, 0), 0.0f);
  EXPECT_EQ(a.second_moment()[3], 0.0f);
  EXPECT_FLOAT_EQ(m(0, 0), 0.1f);
  const std::size_t src[] = {3}, dst[] = {1};
  a.copy_rows(src, dst);
  EXPECT_FLOAT_EQ(m(1, 1), 0.8f);
  a.append_rows(2);
  EXPECT_EQ(a.rows(), 6u);
  EXPECT_EQ(m(5, 1), 0.0f);
  const std::uint8_t remove[] = {1, 0, 1, 0, 0, 0};
  a.remove_rows(remove);
  ASSERT_EQ(a.rows(), 4u);
  EXPECT_FLOAT_EQ(m(0, 1), 0.8f);  // old row 1
  EXPECT_FLOAT_EQ(m(1, 0), 0.7f);  // old row 3
  EXPECT_EQ(m(2, 0), 0.0f);
  EXPECT_EQ(a.step_count(), 1);
  EXPECT_THROW(a.reset_rows(std::vector<std::size_t>{4}), std::out_of_range);
  std::vector<float> wrong(6, 0.0f);
  EXPECT_THROW(a.step(wrong, wrong), std::invalid_argument);
}

TEST(AdamGroup, DoubleParametersAndStateRestore) {
  AdamConfig c;
  c.lr = 0.01f;
  AdamGroup a(2, c), b(2, c);
  a.resize_rows(1);
  std::vector<double> p{0.5, -0.25};
  std::vector<float> pf{0.5f, -0.25f};
  const std::vector<double> g{0.3, -2.0};
  const std::vector<float> gf{0.3f, -2.0f};
  a.step(p, g);
  a.step(p, g);
  // Restore a's state into b and continue both: the results agree.
  b.set_state(a.step_count(), a.first_moment(), a.second_moment());
  EXPECT_EQ(b.rows(), 1u);
  std::vector<double> q = p;
  a.step(p, g);
  b.step(q, g);
  EXPECT_EQ(p, q);
  // Float and double parameters take the same steps up to float rounding.
  AdamGroup f(2, c);
  f.resize_rows(1);
  for (int i = 0; i < 3; ++i) f.step(pf, gf);
  EXPECT_NEAR(pf[0], p[0], 1e-6);
  EXPECT_NEAR(pf[1], p[1], 1e-6);
  const std::vector<float> three(3, 0.0f), two(2, 0.0f);
  EXPECT_THROW(b.set_state(1, three, three), prism3d::Error);
  EXPECT_THROW(b.set_state(1, two, three), prism3d::Error);
  EXPECT_THROW(b.set_state(-1, two, two), prism3d::Error);
}

TEST(GaussianAdam, GroupsScaleAndStepTogether) {
  GaussianLearningRates lrs;
  GaussianAdam opt(3, lrs, 2.0f);
  EXPECT_FLOAT_EQ(opt.lr(GaussianParam::kMeans), 3.2e-4f);
  EXPECT_FLOAT_EQ(opt.lr(GaussianParam::kShRest), 1.25e-4f);
  EXPECT_FLOAT_EQ(opt.group(GaussianParam::kOpacities).config().eps, 1e-15f);
  render::Gaussians g;
  g.resize(3);
  g.set_zero();
  render::GaussianGrads grads;
  grads.resize(3);
  grads.set_zero();
  for (auto* v : {&grads.means, &grads.quats, &grads.log_scales, &grads.opacity_logits, &grads.sh0, &grads.sh_rest})
    for (auto& x : *v) x = 1.0f;
  opt.step(g, grads);
  // First Adam step with eps ~ 0 moves every parameter by exactly -lr.
  EXPECT_NEAR(g.means[4], -3.2e-4f, 1e-9f);
  EXPECT_NEAR(g.opacity_logits[2], -0.05f, 1e-8f);
  EXPECT_NEAR(g.sh_rest[44], -1.25e-4f, 1e-10f);
  opt.append_rows(2);
  EXPECT_EQ(opt.size(), 5u);
  EXPECT_EQ(opt.group(GaussianParam::kShRest).rows(), 5u);
  EXPECT_THROW(opt.step(g, grads), std::invalid_argument);
}

TEST(LrSchedule, ExponentialMatchesGsplatForm) {
  ExponentialLr e{1.6e-4, 0.01, 7000};
  EXPECT_DOUBLE_EQ(e.at(0), 1.6e-4);
  EXPECT_NEAR(e.at(7000), 1.6e-6, 1e-18);
  EXPECT_NEAR(e.at(3500), 1.6e-5, 1e-17);
  // One torch ExponentialLR step: gamma = 0.01^(1/7000).
  EXPECT_NEAR(e.at(1) / e.at(0), std::pow(0.01, 1.0 / 7000), 1e-15);
}

TEST(LrSchedule, LogLinearMatchesInriaForm) {
  LogLinearLr l{1.6e-4, 1.6e-6, 30000};
  EXPECT_NEAR(l.at(0), 1.6e-4, 1e-18);
  EXPECT_NEAR(l.at(15000), 1.6e-5, 1e-17);
  EXPECT_NEAR(l.at(30000), 1.6e-6, 1e-18);
  EXPECT_NEAR(l.at(60000), 1.6e-6, 1e-18);  // clamped
  LogLinearLr d{1e-2, 1e-4, 100, 10, 0.01};
  EXPECT_NEAR(d.at(0), 0.01 * 1e-2, 1e-12);
  EXPECT_NEAR(d.at(10), std::exp(0.9 * std::log(1e-2) + 0.1 * std::log(1e-4)), 1e-12);
}

}  // namespace
}  // namespace prism3d::train
