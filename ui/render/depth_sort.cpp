#include "ui/render/depth_sort.hpp"

#include <algorithm>
#include <array>
#include <cstring>

namespace prism3d::ui {
namespace {

// Maps a float to a uint32 whose unsigned order is the float's order.
inline std::uint32_t orderable(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}

void radix_sort(std::vector<std::uint32_t>& keys, std::vector<std::uint32_t>& values) {
  const std::size_t n = keys.size();
  std::vector<std::uint32_t> k2(n), v2(n);
  constexpr int kBits = 11;
  constexpr std::uint32_t kBuckets = 1u << kBits;
  for (int shift = 0; shift < 32; shift += kBits) {
    std::array<std::size_t, kBuckets> count{};
    for (std::uint32_t k : keys) ++count[(k >> shift) & (kBuckets - 1)];
    std::size_t sum = 0;
    for (auto& c : count) {
      const std::size_t t = c;
      c = sum;
      sum += t;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t dst = count[(keys[i] >> shift) & (kBuckets - 1)]++;
      k2[dst] = keys[i];
      v2[dst] = values[i];
    }
    keys.swap(k2);
    values.swap(v2);
  }
}

}  // namespace

std::vector<std::uint32_t> sort_back_to_front(const DepthSortInput& in, bool force_radix) {
  std::vector<std::uint32_t> idx;
  std::vector<float> depth;
  idx.reserve(in.count);
  depth.reserve(in.count);
  const Eigen::Vector3f r = in.view_row_z;
  for (std::size_t i = 0; i < in.count; ++i) {
    if (in.visible && !in.visible[i]) continue;
    const float* m = in.means + 3 * i;
    const float z = r.x() * m[0] + r.y() * m[1] + r.z() * m[2] + in.view_t_z;
    if (!(z >= in.near_plane)) continue;  // also drops NaN
    idx.push_back(static_cast<std::uint32_t>(i));
    depth.push_back(z);
  }
  if (idx.size() < kRadixThreshold && !force_radix) {
    std::vector<std::uint32_t> order(idx.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return depth[a] > depth[b] || (depth[a] == depth[b] && idx[a] < idx[b]);
    });
    std::vector<std::uint32_t> out(idx.size());
    for (std::size_t i = 0; i < order.size(); ++i) out[i] = idx[order[i]];
    return out;
  }
  // Farthest first = descending depth = ascending complemented key; the sort is stable, so
  // equal depths keep index order like the std::sort branch.
  std::vector<std::uint32_t> keys(idx.size());
  for (std::size_t i = 0; i < idx.size(); ++i) keys[i] = ~orderable(depth[i]);
  radix_sort(keys, idx);
  return idx;
}

}  // namespace prism3d::ui
