#include "core/train/strategy.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace prism3d::train {

Strategy::~Strategy() = default;

namespace {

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

}  // namespace prism3d::train
