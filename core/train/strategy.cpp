#include "core/train/strategy.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace prism3d::train {

Strategy::~Strategy() = default;

namespace {

template <typename F>
void for_each_array_pair(render::Gaussians& a, const render::Gaussians& b, F&& f) {
  f(a.means, b.means, std::size_t(3));
  f(a.quats, b.quats, std::size_t(4));
  f(a.log_scales, b.log_scales, std::size_t(3));
  f(a.opacity_logits, b.opacity_logits, std::size_t(1));
  f(a.sh0, b.sh0, std::size_t(3));
  f(a.sh_rest, b.sh_rest, std::size_t(render::kShRestCoeffs) * 3);
}

template <typename F>
void for_each_array(render::Gaussians& g, F&& f) {
  f(g.means, std::size_t(3));
  f(g.quats, std::size_t(4));
  f(g.log_scales, std::size_t(3));
  f(g.opacity_logits, std::size_t(1));
  f(g.sh0, std::size_t(3));
  f(g.sh_rest, std::size_t(render::kShRestCoeffs) * 3);
}

}  // namespace

void append_gaussian_rows(render::Gaussians& g, std::span<const std::size_t> src) {
  const std::size_t n = g.size();
  for (std::size_t s : src)
    if (s >= n) throw std::out_of_range("append_gaussian_rows: row index out of range");
  for_each_array(g, [&](std::vector<float>& a, std::size_t w) {
    a.resize((n + src.size()) * w);
    for (std::size_t k = 0; k < src.size(); ++k)
      std::copy_n(a.begin() + src[k] * w, w, a.begin() + (n + k) * w);
  });
}

void copy_gaussian_rows(render::Gaussians& g, std::span<const std::size_t> src,
                        std::span<const std::size_t> dst) {
  if (src.size() != dst.size()) throw std::invalid_argument("copy_gaussian_rows: size mismatch");
  const std::size_t n = g.size();
  for (std::size_t k = 0; k < src.size(); ++k)
    if (src[k] >= n || dst[k] >= n)
      throw std::out_of_range("copy_gaussian_rows: row index out of range");
  for_each_array(g, [&](std::vector<float>& a, std::size_t w) {
    for (std::size_t k = 0; k < src.size(); ++k)
      std::copy_n(a.begin() + src[k] * w, w, a.begin() + dst[k] * w);
  });
}

void remove_gaussian_rows(render::Gaussians& g, std::span<const std::uint8_t> remove) {
  const std::size_t n = g.size();
  if (remove.size() != n) throw std::invalid_argument("remove_gaussian_rows: mask size differs");
  for_each_array(g, [&](std::vector<float>& a, std::size_t w) {
    std::size_t out = 0;
    for (std::size_t r = 0; r < n; ++r) {
      if (remove[r]) continue;
      if (out != r) std::copy_n(a.begin() + r * w, w, a.begin() + out * w);
      ++out;
    }
    a.resize(out * w);
  });
}

render::Gaussians take_gaussian_rows(render::Gaussians& g, std::span<const std::uint8_t> take) {
  const std::size_t n = g.size();
  if (take.size() != n) throw std::invalid_argument("take_gaussian_rows: mask size differs");
  render::Gaussians out;
  for_each_array_pair(out, g, [&](std::vector<float>& dst, const std::vector<float>& src, std::size_t w) {
    for (std::size_t r = 0; r < n; ++r)
      if (take[r]) dst.insert(dst.end(), src.begin() + r * w, src.begin() + (r + 1) * w);
  });
  remove_gaussian_rows(g, take);
  return out;
}

void append_gaussians(render::Gaussians& g, const render::Gaussians& src) {
  for_each_array_pair(g, src, [](std::vector<float>& dst, const std::vector<float>& from, std::size_t) {
    dst.insert(dst.end(), from.begin(), from.end());
  });
}

}  // namespace prism3d::train
