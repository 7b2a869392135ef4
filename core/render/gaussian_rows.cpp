#include "core/render/gaussian_rows.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace prism3d::render {

namespace {

template <typename F>
void for_each_array_pair(Gaussians& a, const Gaussians& b, F&& f) {
  f(a.means, b.means, std::size_t(3));
  f(a.quats, b.quats, std::size_t(4));
  f(a.log_scales, b.log_scales, std::size_t(3));
  f(a.opacity_logits, b.opacity_logits, std::size_t(1));
  f(a.sh0, b.sh0, std::size_t(3));
  f(a.sh_rest, b.sh_rest, std::size_t(kShRestCoeffs) * 3);
}

template <typename F>
void for_each_array(Gaussians& g, F&& f) {
  f(g.means, std::size_t(3));
  f(g.quats, std::size_t(4));
  f(g.log_scales, std::size_t(3));
  f(g.opacity_logits, std::size_t(1));
  f(g.sh0, std::size_t(3));
  f(g.sh_rest, std::size_t(kShRestCoeffs) * 3);
}

// The id a row made by copying gets (only where g tracks ids).
void push_new_ids(Gaussians& g, std::size_t count) {
  for (std::size_t k = 0; k < count; ++k) g.ids.push_back(g.next_id++);
}

void require_ids(const Gaussians& g, const char* what) {
  if (!g.has_ids() && g.size() > 0) throw std::invalid_argument(std::string(what) + ": the Gaussians carry no ids");
}

}  // namespace

void append_gaussian_rows(Gaussians& g, std::span<const std::size_t> src) {
  const std::size_t n = g.size();
  for (std::size_t s : src)
    if (s >= n) throw std::out_of_range("append_gaussian_rows: row index out of range");
  if (g.has_ids()) push_new_ids(g, src.size());
  for_each_array(g, [&](std::vector<float>& a, std::size_t w) {
    a.resize((n + src.size()) * w);
    for (std::size_t k = 0; k < src.size(); ++k) std::copy_n(a.begin() + src[k] * w, w, a.begin() + (n + k) * w);
  });
}

void copy_gaussian_rows(Gaussians& g, std::span<const std::size_t> src, std::span<const std::size_t> dst) {
  if (src.size() != dst.size()) throw std::invalid_argument("copy_gaussian_rows: size mismatch");
  const std::size_t n = g.size();
  for (std::size_t k = 0; k < src.size(); ++k)
    if (src[k] >= n || dst[k] >= n) throw std::out_of_range("copy_gaussian_rows: row index out of range");
  if (g.has_ids())
    for (std::size_t k = 0; k < src.size(); ++k)
      if (src[k] != dst[k]) g.ids[dst[k]] = g.next_id++;
  for_each_array(g, [&](std::vector<float>& a, std::size_t w) {
    for (std::size_t k = 0; k < src.size(); ++k) std::copy_n(a.begin() + src[k] * w, w, a.begin() + dst[k] * w);
  });
}

void remove_gaussian_rows(Gaussians& g, std::span<const std::uint8_t> remove) {
  const std::size_t n = g.size();
  if (remove.size() != n) throw std::invalid_argument("remove_gaussian_rows: mask size differs");
  if (g.has_ids()) {
    std::size_t out = 0;
    for (std::size_t r = 0; r < n; ++r)
      if (!remove[r]) g.ids[out++] = g.ids[r];
    g.ids.resize(out);
  }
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

Gaussians take_gaussian_rows(Gaussians& g, std::span<const std::uint8_t> take) {
  const std::size_t n = g.size();
  if (take.size() != n) throw std::invalid_argument("take_gaussian_rows: mask size differs");
  Gaussians out;
  for_each_array_pair(out, g, [&](std::vector<float>& dst, const std::vector<float>& src, std::size_t w) {
    for (std::size_t r = 0; r < n; ++r)
      if (take[r]) dst.insert(dst.end(), src.begin() + r * w, src.begin() + (r + 1) * w);
  });
  out.next_id = g.next_id;
  if (g.has_ids())
    for (std::size_t r = 0; r < n; ++r)
      if (take[r]) out.ids.push_back(g.ids[r]);
  remove_gaussian_rows(g, take);
  return out;
}

void append_gaussians(Gaussians& g, const Gaussians& src) {
  // An emptied set that tracked ids (everything deleted, then undone) takes src's ids back.
  const bool tracked = g.has_ids() || (g.size() == 0 && src.has_ids());
  if (tracked && src.has_ids()) {
    g.ids.insert(g.ids.end(), src.ids.begin(), src.ids.end());
    for (std::uint64_t id : src.ids) g.next_id = std::max(g.next_id, id + 1);
  } else if (tracked) {
    push_new_ids(g, src.size());
  }
  for_each_array_pair(g, src, [](std::vector<float>& dst, const std::vector<float>& from, std::size_t) {
    dst.insert(dst.end(), from.begin(), from.end());
  });
}

Gaussians select_gaussian_rows(const Gaussians& g, std::span<const std::size_t> rows) {
  const std::size_t n = g.size();
  const std::size_t w_rest = std::size_t(kShRestCoeffs) * 3;
  const bool rest = g.sh_rest.size() == n * w_rest;
  Gaussians out;
  out.resize(rows.size());
  out.next_id = g.next_id;
  if (g.has_ids()) out.ids.resize(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::size_t i = rows[k];
    if (i >= n) throw std::out_of_range("select_gaussian_rows: row index out of range");
    if (g.has_ids()) out.ids[k] = g.ids[i];
    std::copy_n(&g.means[3 * i], 3, &out.means[3 * k]);
    std::copy_n(&g.quats[4 * i], 4, &out.quats[4 * k]);
    std::copy_n(&g.log_scales[3 * i], 3, &out.log_scales[3 * k]);
    out.opacity_logits[k] = g.opacity_logits[i];
    std::copy_n(&g.sh0[3 * i], 3, &out.sh0[3 * k]);
    if (rest) std::copy_n(&g.sh_rest[i * w_rest], w_rest, &out.sh_rest[k * w_rest]);
  }
  return out;
}

Gaussians select_unmasked_rows(const Gaussians& g, std::span<const std::uint8_t> drop) {
  if (drop.size() != g.size()) throw std::invalid_argument("select_unmasked_rows: mask size differs");
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < drop.size(); ++i)
    if (!drop[i]) keep.push_back(i);
  return select_gaussian_rows(g, keep);
}

void assign_gaussian_ids(Gaussians& g) {
  g.ids.clear();
  push_new_ids(g, g.size());
}

std::vector<std::uint64_t> ids_of_rows(const Gaussians& g, std::span<const std::uint8_t> rows) {
  if (rows.size() != g.size()) throw std::invalid_argument("ids_of_rows: mask size differs");
  require_ids(g, "ids_of_rows");
  std::vector<std::uint64_t> out;
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (rows[r]) out.push_back(g.ids[r]);
  return out;
}

std::vector<std::uint8_t> rows_with_ids(const Gaussians& g, std::span<const std::uint64_t> ids) {
  require_ids(g, "rows_with_ids");
  std::vector<std::uint64_t> wanted(ids.begin(), ids.end());
  std::sort(wanted.begin(), wanted.end());
  std::vector<std::uint8_t> mask(g.size(), 0);
  for (std::size_t r = 0; r < g.size(); ++r)
    mask[r] = std::binary_search(wanted.begin(), wanted.end(), g.ids[r]) ? 1 : 0;
  return mask;
}

}  // namespace prism3d::render
