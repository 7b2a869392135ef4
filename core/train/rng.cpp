#include "core/train/rng.hpp"

#include <cstdlib>
#include <sstream>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace prism3d::train {

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // 1 - uniform() lies in (0, 1], so the log is finite.
  const double r = std::sqrt(-2.0 * std::log(1.0 - uniform()));
  const double theta = 2.0 * std::numbers::pi * uniform();
  spare_ = r * std::sin(theta);
  has_spare_ = true;
  return r * std::cos(theta);
}

void Rng::normals(std::span<double> out) {
  std::size_t k = 0;
  if (k < out.size() && has_spare_) out[k++] = spare_, has_spare_ = false;
  const std::size_t pairs = (out.size() - k + 1) / 2;
  uniforms_.resize(2 * pairs);
  for (double& x : uniforms_) x = uniform();
  const double* u = uniforms_.data();
  double* o = out.data() + k;
  const std::size_t rest = out.size() - k;
  const std::ptrdiff_t np = static_cast<std::ptrdiff_t>(pairs);
  double last_sin = 0.0;
#pragma omp parallel for schedule(static) if (np > 4096)
  for (std::ptrdiff_t p = 0; p < np; ++p) {
    const double r = std::sqrt(-2.0 * std::log(1.0 - u[2 * p]));
    const double theta = 2.0 * std::numbers::pi * u[2 * p + 1];
    const std::size_t j = 2 * std::size_t(p);
    o[j] = r * std::cos(theta);
    const double s = r * std::sin(theta);
    if (j + 1 < rest)
      o[j + 1] = s;
    else
      last_sin = s;  // an odd count leaves the pair's second value for the next call
  }
  if (rest % 2 == 1) spare_ = last_sin, has_spare_ = true;
}

std::vector<std::size_t> Rng::sample_weighted(std::span<const float> weights, std::size_t count) {
  std::vector<double> cdf(weights.size());
  double total = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (!(weights[i] >= 0.0f)) throw std::invalid_argument("sample_weighted: negative or NaN weight");
    total += weights[i];
    cdf[i] = total;
  }
  std::vector<std::size_t> out;
  if (count == 0) return out;
  if (!(total > 0.0)) throw std::invalid_argument("sample_weighted: all weights are zero");
  out.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double u = uniform() * total;
    // First index whose cumulative weight exceeds u: zero-weight entries are never chosen.
    auto it = std::upper_bound(cdf.begin(), cdf.end(), u);
    if (it == cdf.end()) --it;  // u == total can only happen through rounding
    while (it != cdf.begin() && weights[static_cast<std::size_t>(it - cdf.begin())] == 0.0f) --it;
    out.push_back(static_cast<std::size_t>(it - cdf.begin()));
  }
  return out;
}

std::string Rng::save_state() const {
  std::ostringstream out;
  out.precision(17);
  out << engine_ << ' ' << (has_spare_ ? 1 : 0) << ' ' << std::hexfloat << spare_;
  return out.str();
}

bool Rng::load_state(const std::string& text) {
  std::istringstream in(text);
  std::mt19937_64 e;
  int spare_flag = 0;
  std::string spare_text;
  if (!(in >> e >> spare_flag >> spare_text)) return false;
  engine_ = e;
  has_spare_ = spare_flag != 0;
  spare_ = std::strtod(spare_text.c_str(), nullptr);  // hexfloat round-trips exactly
  return true;
}

}  // namespace prism3d::train
