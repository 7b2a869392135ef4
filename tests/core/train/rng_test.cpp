#include "core/train/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/common/error.hpp"
#include "core/train/background.hpp"

namespace prism3d::train {
namespace {

TEST(Rng, DeterministicForASeed) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double ua = a.uniform(), na = a.normal();
    EXPECT_EQ(ua, b.uniform());
    EXPECT_EQ(na, b.normal());
    differs = differs || ua != c.uniform();
    c.normal();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, UniformAndNormalMoments) {
  Rng r(1);
  const int n = 40000;
  double su = 0, sn = 0, sn2 = 0, umin = 1, umax = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    su += u;
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_GE(umin, 0.0);
  EXPECT_LT(umax, 1.0);
  EXPECT_NEAR(su / n, 0.5, 0.01);
  EXPECT_NEAR(sn / n, 0.0, 0.02);
  EXPECT_NEAR(sn2 / n, 1.0, 0.03);
}

TEST(Rng, WeightedSamplingFollowsTheWeights) {
  Rng r(7);
  const std::vector<float> w{0.6f, 0.0f, 0.3f, 0.1f};
  const auto s = r.sample_weighted(w, 20000);
  ASSERT_EQ(s.size(), 20000u);
  std::vector<int> count(4, 0);
  for (auto i : s) ++count[i];
  EXPECT_EQ(count[1], 0);
  EXPECT_NEAR(count[0] / 20000.0, 0.6, 0.015);
  EXPECT_NEAR(count[2] / 20000.0, 0.3, 0.015);
  EXPECT_NEAR(count[3] / 20000.0, 0.1, 0.01);
  EXPECT_THROW(r.sample_weighted(std::vector<float>{0.0f, 0.0f}, 1), std::invalid_argument);
  EXPECT_THROW(r.sample_weighted(std::vector<float>{1.0f, -1.0f}, 1), std::invalid_argument);
  EXPECT_TRUE(r.sample_weighted(std::vector<float>{0.0f}, 0).empty());
}

TEST(Background, RandomIsUniformInUnitCubeAndSeeded) {
  Rng a(3), b(3);
  for (int i = 0; i < 50; ++i) {
    const auto c = training_background(BackgroundMode::kRandom, a);
    EXPECT_EQ(c, training_background(BackgroundMode::kRandom, b));
    EXPECT_TRUE((c.array() >= 0.0f).all() && (c.array() <= 1.0f).all());
  }
  EXPECT_EQ(training_background(BackgroundMode::kBlack, a), Eigen::Vector3f::Zero());
  EXPECT_EQ(training_background(BackgroundMode::kWhite, a), Eigen::Vector3f::Ones());
  EXPECT_EQ(from_string<BackgroundMode>("random"), BackgroundMode::kRandom);
  EXPECT_EQ(from_string<BackgroundMode>("white"), BackgroundMode::kWhite);
  EXPECT_THROW(from_string<BackgroundMode>("grey"), prism3d::Error);
}

}  // namespace
}  // namespace prism3d::train

// The batched draw behind the MCMC noise must be the sequence of single draws, whatever the
// count's parity, a pending spare value, or whether its Box-Muller pairs run on threads.
TEST(Rng, NormalsEqualSingleDrawsInOrder) {
  for (std::size_t lead : {0u, 1u}) {
    for (std::size_t count : {0u, 1u, 2u, 3u, 10u, 20001u, 20002u}) {
      prism3d::train::Rng a(42), b(42);
      for (std::size_t k = 0; k < lead; ++k) EXPECT_EQ(a.normal(), b.normal());
      std::vector<double> batch(count);
      a.normals(batch);
      for (std::size_t k = 0; k < count; ++k) ASSERT_EQ(batch[k], b.normal()) << "count " << count << " at " << k;
      for (int k = 0; k < 3; ++k) EXPECT_EQ(a.normal(), b.normal()) << "state after " << count;
      EXPECT_EQ(a.save_state(), b.save_state());
    }
  }
}
