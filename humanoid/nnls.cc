#include "humanoid/nnls.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <vector>

namespace oilc::humanoid {

Eigen::VectorXd non_negative_least_squares(const Eigen::MatrixXd& h, const Eigen::VectorXd& c,
                                           int* outer_steps, bool* converged) {
  const Eigen::Index m = c.size();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(m);
  std::vector<Eigen::Index> passive;  // the variables free to be positive
  std::vector<bool> in_passive(static_cast<size_t>(m), false);
  const double scale = std::max({1.0, c.cwiseAbs().maxCoeff(), h.cwiseAbs().maxCoeff()});
  const double tol = 1e-12 * scale;
  const int max_outer = 3 * static_cast<int>(m);
  int outer = 0;
  bool kkt = false;
  Eigen::VectorXd s(m);
  auto solve_passive = [&]() {  // s: the unconstrained minimiser on the passive set, 0 elsewhere
    const auto k = static_cast<Eigen::Index>(passive.size());
    Eigen::MatrixXd hp(k, k);
    Eigen::VectorXd cp(k);
    for (Eigen::Index r = 0; r < k; ++r) {
      cp[r] = c[passive[static_cast<size_t>(r)]];
      for (Eigen::Index q = 0; q < k; ++q)
        hp(r, q) = h(passive[static_cast<size_t>(r)], passive[static_cast<size_t>(q)]);
    }
    const Eigen::VectorXd sp = hp.ldlt().solve(cp);
    s.setZero();
    for (Eigen::Index r = 0; r < k; ++r) s[passive[static_cast<size_t>(r)]] = sp[r];
  };
  while (outer < max_outer) {
    const Eigen::VectorXd w = c - h * x;  // minus the gradient
    Eigen::Index best = -1;
    double best_w = tol;
    for (Eigen::Index i = 0; i < m; ++i) {
      if (!in_passive[static_cast<size_t>(i)] && w[i] > best_w) {
        best_w = w[i];
        best = i;
      }
    }
    if (best < 0) {
      kkt = true;  // w <= tol on the active set, w = 0 on the passive one
      break;
    }
    passive.push_back(best);
    in_passive[static_cast<size_t>(best)] = true;
    ++outer;
    for (;;) {
      solve_passive();
      double alpha = 1.0;
      bool feasible = true;
      for (Eigen::Index i : passive) {
        if (s[i] <= 0.0) {
          feasible = false;
          alpha = std::min(alpha, x[i] / (x[i] - s[i]));
        }
      }
      if (feasible) {
        x = s;
        break;
      }
      x += alpha * (s - x);
      // Variables that reached zero leave the passive set.
      std::vector<Eigen::Index> kept;
      for (Eigen::Index i : passive) {
        if (x[i] > tol) {
          kept.push_back(i);
        } else {
          x[i] = 0.0;
          in_passive[static_cast<size_t>(i)] = false;
        }
      }
      passive.swap(kept);
      if (passive.empty()) break;
    }
  }
  if (outer_steps) *outer_steps = outer;
  if (converged) *converged = kkt;
  return x;
}

}  // namespace oilc::humanoid
