#include "core/train/strategy.hpp"

#include <gtest/gtest.h>

namespace prism3d::train {
namespace {

render::Gaussians numbered(std::size_t n) {
  render::Gaussians g;
  g.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) g.means[i * 3 + k] = float(i);
    for (int k = 0; k < 4; ++k) g.quats[i * 4 + k] = float(i);
    for (int k = 0; k < 3; ++k) g.log_scales[i * 3 + k] = float(i);
    g.opacity_logits[i] = float(i);
    for (int k = 0; k < 3; ++k) g.sh0[i * 3 + k] = float(i);
    for (int k = 0; k < 45; ++k) g.sh_rest[i * 45 + k] = float(i);
  }
  return g;
}

void expect_row(const render::Gaussians& g, std::size_t row, float id) {
  EXPECT_EQ(g.means[row * 3 + 2], id);
  EXPECT_EQ(g.quats[row * 4 + 3], id);
  EXPECT_EQ(g.log_scales[row * 3], id);
  EXPECT_EQ(g.opacity_logits[row], id);
  EXPECT_EQ(g.sh0[row * 3 + 1], id);
  EXPECT_EQ(g.sh_rest[row * 45 + 44], id);
}

TEST(GaussianRows, AppendCopyRemove) {
  auto g = numbered(4);
  const std::size_t src[] = {2, 0, 2};
  append_gaussian_rows(g, src);
  ASSERT_EQ(g.size(), 7u);
  EXPECT_EQ(g.sh_rest.size(), 7u * 45u);
  expect_row(g, 4, 2);
  expect_row(g, 5, 0);
  expect_row(g, 6, 2);
  const std::size_t from[] = {3}, to[] = {1};
  copy_gaussian_rows(g, from, to);
  expect_row(g, 1, 3);
  const std::uint8_t remove[] = {1, 0, 0, 1, 1, 0, 0};
  remove_gaussian_rows(g, remove);
  ASSERT_EQ(g.size(), 4u);
  expect_row(g, 0, 3);
  expect_row(g, 1, 2);
  expect_row(g, 2, 0);
  expect_row(g, 3, 2);
  EXPECT_THROW(append_gaussian_rows(g, std::vector<std::size_t>{9}), std::out_of_range);
  EXPECT_THROW(remove_gaussian_rows(g, std::vector<std::uint8_t>{1}), std::invalid_argument);
}

TEST(GaussianRows, TakeThenAppendRestoresEveryAttribute) {
  auto g = numbered(5);
  const std::uint8_t take[] = {0, 1, 0, 1, 0};
  const render::Gaussians taken = take_gaussian_rows(g, take);
  ASSERT_EQ(taken.size(), 2u);
  EXPECT_EQ(taken.sh_rest.size(), 2u * 45u);
  expect_row(taken, 0, 1);
  expect_row(taken, 1, 3);
  ASSERT_EQ(g.size(), 3u);
  expect_row(g, 1, 2);
  append_gaussians(g, taken);
  ASSERT_EQ(g.size(), 5u);
  expect_row(g, 3, 1);
  expect_row(g, 4, 3);
  EXPECT_THROW(take_gaussian_rows(g, std::vector<std::uint8_t>{1}), std::invalid_argument);
}

TEST(StrategyStepResult, TopologyChange) {
  StrategyStepResult r;
  EXPECT_FALSE(r.topology_changed());
  r.noise_applied = true;
  EXPECT_FALSE(r.topology_changed());
  r.pruned = 1;
  EXPECT_TRUE(r.topology_changed());
}

}  // namespace
}  // namespace prism3d::train
