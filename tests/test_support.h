#pragma once
// Helpers shared by the test suites.
#include <algorithm>
#include <complex>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/lifted_model.h"

namespace oilc::testing_support {

/// One axis, constant gains, thesis b and k_xi.
inline LiftedSpec constant_spec(int n, double t_iter, double kf, double kl) {
  LiftedSpec s;
  s.n = n;
  s.T = t_iter / n;
  s.gains = {{kf, kl}};
  return s;
}

/// Greedy nearest matching of two eigenvalue lists of equal size; the largest distance.
inline double matched_distance(std::vector<std::complex<double>> a, std::vector<std::complex<double>> b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (const auto& z : a) {
    auto it = std::min_element(b.begin(), b.end(), [&](const auto& p, const auto& q) {
      return std::abs(p - z) < std::abs(q - z);
    });
    if (it == b.end()) break;
    worst = std::max(worst, std::abs(*it - z));
    b.erase(it);
  }
  return worst;
}

}  // namespace oilc::testing_support
