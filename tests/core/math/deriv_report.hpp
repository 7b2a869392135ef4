#pragma once
// Collects the worst analytic-vs-reference derivative error of a test binary and prints it at exit,
// so the number lands in the test log (grep "[deriv-report]").
#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>

namespace prism3d::test {

class DerivReport {
 public:
  static DerivReport& get() {
    static DerivReport r;
    return r;
  }
  // Relative error max|a−b| / max(max|b|, floor), recorded under `what`; returns it.
  template <class A, class B>
  double record(const std::string& what, const A& analytic, const B& reference, double floor = 1e-12) {
    const double diff = (analytic - reference).cwiseAbs().maxCoeff();
    const double scale = std::max(reference.cwiseAbs().maxCoeff(), floor);
    const double rel = diff / scale;
    double& w = worst_[what];
    w = std::max(w, rel);
    return rel;
  }
  ~DerivReport() {
    for (const auto& [k, v] : worst_) std::printf("[deriv-report] %-40s worst relative error %.3e\n", k.c_str(), v);
  }

 private:
  std::map<std::string, double> worst_;
};

}  // namespace prism3d::test
