#include "analysis/spectrum.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "model/errors.h"

namespace oilc {

std::vector<Complex> dense_eigenvalues(const Eigen::MatrixXd& A) {
  if (A.rows() != A.cols()) throw NumericalError("dense_eigenvalues: matrix is not square");
  if (!A.allFinite()) throw NumericalError("dense_eigenvalues: matrix has non-finite entries");
  Eigen::EigenSolver<Eigen::MatrixXd> solver(A, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) {
    throw NumericalError("dense_eigenvalues: the QR iteration did not converge");
  }
  const Eigen::VectorXcd ev = solver.eigenvalues();
  return std::vector<Complex>(ev.data(), ev.data() + ev.size());
}

double spectral_radius(const std::vector<Complex>& eigenvalues) {
  double r = 0.0;
  for (const Complex& z : eigenvalues) r = std::max(r, std::abs(z));
  return r;
}

double norm2(const Eigen::MatrixXd& A) {
  if (!A.allFinite()) throw NumericalError("norm2: matrix has non-finite entries");
  Eigen::BDCSVD<Eigen::MatrixXd> svd(A);
  return svd.singularValues().size() ? svd.singularValues()(0) : 0.0;
}

TransientPeak transient_peak(const Eigen::MatrixXd& A, int max_power) {
  TransientPeak t;
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(A.rows(), A.cols());
  for (int k = 1; k <= max_power; ++k) {
    P = A * P;
    const double nk = norm2(P);
    t.searched = k;
    if (!std::isfinite(nk)) throw NumericalError("transient_peak: ||A^k|| overflowed");
    if (nk > t.peak) {
      t.peak = nk;
      t.at = k;
    }
    if (nk < 1e-6 * t.peak) {
      t.complete = true;
      break;
    }
  }
  return t;
}

void sort_by_modulus(std::vector<Complex>& values) {
  std::sort(values.begin(), values.end(), [](const Complex& a, const Complex& b) {
    const double ma = std::abs(a), mb = std::abs(b);
    if (ma != mb) return ma > mb;
    return std::arg(a) < std::arg(b);
  });
}

}  // namespace oilc
