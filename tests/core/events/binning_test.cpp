// Event slicing by exposure (binary search), per-pixel grouping and per-bin signed counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/events/binning.hpp"

namespace prism3d::events {
namespace {

io::EventStream random_stream(int n, int w, int h, double t_max, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ut(0.0, t_max);
  std::vector<double> t(n);
  for (auto& v : t) v = ut(rng);
  std::sort(t.begin(), t.end());
  io::EventStream s;
  s.width = w;
  s.height = h;
  s.t = t;
  for (int i = 0; i < n; ++i) {
    s.x.push_back(static_cast<std::uint16_t>(rng() % w));
    s.y.push_back(static_cast<std::uint16_t>(rng() % h));
    s.p.push_back(rng() % 2 ? 1 : -1);
  }
  return s;
}

TEST(Slice, MatchesLinearScanIncludingEdges) {
  io::EventStream s = random_stream(2000, 5, 4, 1.0, 3);
  // Duplicate timestamps and events exactly on the window edges.
  s.t[100] = s.t[101] = s.t[102] = s.t[99];
  const double t0 = s.t[99], t1 = s.t[1500];
  const EventRange r = slice_events(s, t0, t1);
  std::size_t lo = 0;
  while (lo < s.size() && s.t[lo] < t0) ++lo;
  std::size_t hi = lo;
  while (hi < s.size() && s.t[hi] <= t1) ++hi;
  EXPECT_EQ(r.begin, lo);
  EXPECT_EQ(r.end, hi);
  EXPECT_EQ(r.begin, 99u);
  EXPECT_EQ(slice_events(s, 2.0, 3.0).size(), 0u);
  EXPECT_EQ(slice_events(io::EventStream{}, 0.0, 1.0).size(), 0u);
  EXPECT_THROW(slice_events(s, 1.0, 0.5), Error);
}

TEST(Bin, CountsPerBinAndOutsideEventsIgnored) {
  io::EventStream s;
  s.width = 3;
  s.height = 2;
  // (t, x, y, p): before, inside at the edges, inside, after the exposure [1, 2] with 4 bins.
  const std::vector<std::tuple<double, int, int, int>> ev = {
      {0.5, 0, 0, 1},  {1.0, 0, 0, 1},  {1.1, 0, 0, 1},  {1.24, 0, 0, -1}, {1.25, 2, 1, 1},
      {1.6, 2, 1, -1}, {1.6, 2, 1, -1}, {1.99, 1, 0, 1}, {2.0, 1, 0, 1},   {2.5, 1, 0, 1}};
  for (const auto& [t, x, y, p] : ev) {
    s.t.push_back(t);
    s.x.push_back(x);
    s.y.push_back(y);
    s.p.push_back(p);
  }
  const EventBins b = bin_events(s, 1.0, 2.0, 4, 3, 2);
  ASSERT_EQ(b.counts.size(), 4u * 6u);
  EXPECT_EQ(b.at(0, 0, 0), 1);   // 1.0 +, 1.1 +, 1.24 -; 0.5 ignored
  EXPECT_EQ(b.at(1, 2, 1), 1);   // 1.25 is the start of bin 1
  EXPECT_EQ(b.at(2, 2, 1), -2);  // both 1.6 events
  EXPECT_EQ(b.at(3, 1, 0), 2);   // 1.99 and the closing edge 2.0; 2.5 ignored
  int total = 0;
  for (int v : b.counts) total += v;
  EXPECT_EQ(total, 1 + 1 - 2 + 2);

  const PixelEvents pe = gather_pixel_events(s, 1.0, 2.0, 3, 2);
  EXPECT_EQ(pe.count(), 8u);
  EXPECT_EQ(pe.offsets[1] - pe.offsets[0], 3u);  // pixel (0,0)
  EXPECT_EQ(pe.offsets[6] - pe.offsets[5], 3u);  // pixel (2,1)
  EXPECT_DOUBLE_EQ(pe.t[pe.offsets[5]], 1.25);   // time order kept within a pixel
  const EventBins b2 = bin_events(pe, 4);
  EXPECT_EQ(b2.counts, b.counts);
}

TEST(Bin, RandomStreamAgreesWithDirectFormula) {
  const io::EventStream s = random_stream(5000, 7, 5, 10.0, 11);
  const double t0 = 2.5, t1 = 7.25;
  const int nb = 13;
  const EventBins b = bin_events(s, t0, t1, nb, 7, 5);
  std::vector<int> expected(static_cast<std::size_t>(nb) * 35, 0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.t[i] < t0 || s.t[i] > t1) continue;
    int k = static_cast<int>(std::floor((s.t[i] - t0) / ((t1 - t0) / nb)));
    if (k == nb) k = nb - 1;
    expected[(static_cast<std::size_t>(k) * 5 + s.y[i]) * 7 + s.x[i]] += s.p[i];
  }
  EXPECT_EQ(std::vector<int>(b.counts.begin(), b.counts.end()), expected);
  EXPECT_EQ(bin_events(gather_pixel_events(s, t0, t1, 7, 5), nb).counts, b.counts);
}

TEST(Bin, EmptyAndZeroLengthExposures) {
  const io::EventStream s = random_stream(100, 4, 4, 1.0, 5);
  const EventBins none = bin_events(s, 3.0, 4.0, 13, 4, 4);  // after all events
  for (int v : none.counts) EXPECT_EQ(v, 0);
  const EventBins zero = bin_events(s, s.t[50], s.t[50], 13, 4, 4);  // sharp frame
  for (int v : zero.counts) EXPECT_EQ(v, 0);
  EXPECT_EQ(gather_pixel_events(s, s.t[50], s.t[50], 4, 4).count(), 0u);
  const EventBins empty = bin_events(io::EventStream{}, 0.0, 1.0, 13, 4, 4);
  EXPECT_EQ(empty.counts.size(), 13u * 16u);
  EXPECT_THROW(bin_events(s, 0.0, 1.0, 0, 4, 4), Error);
}

TEST(Bin, EventOutsideTheImageNamesItsIndex) {
  io::EventStream s = random_stream(50, 4, 4, 1.0, 9);
  s.x[17] = 10;
  try {
    bin_events(s, 0.0, 1.0, 4, 4, 4);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("event 17"), std::string::npos) << e.what();
  }
  EXPECT_THROW(gather_pixel_events(s, 0.0, 1.0, 4, 4), Error);
}

}  // namespace
}  // namespace prism3d::events
