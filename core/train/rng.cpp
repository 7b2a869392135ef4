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
