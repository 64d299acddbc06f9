#pragma once
// Spectra of iteration matrices: dense eigenvalues (Eigen), the spectral radius of (2.30), the
// largest singular value (monotonic convergence in the 2-norm) and the transient peak
// max_k ||A^k||_2, which [BTA06] warns can be huge although rho < 1.
#include <Eigen/Core>
#include <complex>
#include <vector>

namespace oilc {

using Complex = std::complex<double>;

/// Eigenvalues of a real square matrix by Eigen's real Schur decomposition.
/// NumericalError if the QR iteration does not converge or the matrix holds non-finite values.
std::vector<Complex> dense_eigenvalues(const Eigen::MatrixXd& A);

/// max |lambda_i| (2.30).
double spectral_radius(const std::vector<Complex>& eigenvalues);

/// Largest singular value ||A||_2.
double norm2(const Eigen::MatrixXd& A);

struct TransientPeak {
  double peak = 1.0;     /**< max_{0 <= k <= k_searched} ||A^k||_2 (k = 0 gives 1) */
  int at = 0;            /**< the k where it occurs */
  int searched = 0;      /**< powers examined */
  bool complete = false; /**< the powers had decayed below peak * 1e-6: no later maximum */
};

/// Powers A^k searched for the transient peak unless a caller says otherwise (--max-power).
inline constexpr int kDefaultMaxPower = 400;
inline constexpr int kMaxPowerLimit = 100000; /**< the largest --max-power accepted */

/// Powers A^k up to `max_power`, stopping early once ||A^k||_2 has decayed to 1e-6 of the peak.
TransientPeak transient_peak(const Eigen::MatrixXd& A, int max_power = kDefaultMaxPower);

/// Sorts by decreasing modulus, then by argument (a deterministic order for output).
void sort_by_modulus(std::vector<Complex>& values);

}  // namespace oilc
