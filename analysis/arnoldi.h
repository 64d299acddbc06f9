#pragma once
// The matrix-free route to the spectral radius (docs/lifted-model.md): the iteration map applied
// to a vector by propagating it through the n step maps, and Spectra's implicitly restarted
// Arnoldi method (GenEigsSolver) on that operator for the few eigenvalues of largest modulus.
//
// One product costs O(n (a + a P^2)) (a axes, P plant states) instead of the dense route's
// O(n^3) build and O(n^3) eigensolver: the learned DCM r_k = sum_m w_m u_{k+m} is carried by the
// geometric weights w_m = (beta + gamma alpha) gamma^{m-1} as two running sums (one over the
// offsets the vector brings in, built backward; one over the offsets learned during the
// iteration, forward), never re-summed. Any gains per waypoint, per-axis gains with turning,
// both terminals, both error signals, nominal or mismatched plant, with or without the Q-filter
// (the history u_{-w}..u_{-1} after the offsets, as in the builders).
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "analysis/iteration_model.h"
#include "analysis/spectrum.h"

namespace oilc {

/// The iteration matrix of `m` as an operator: y = A x without forming A. The state layout is
/// that of build_iteration_matrix (nominal: (x, u_0..u_{n-1}[, u_{-w}..u_{-1}]); mismatched: (Y,
/// u_0..u_{n-1}[, history]), per axis interleaved; planar maps into the frame of the next iteration).
class IterationOperator {
 public:
  using Scalar = double;  // what Spectra's operator concept asks for
  explicit IterationOperator(const IterationModel& m);
  ~IterationOperator();
  IterationOperator(IterationOperator&&) noexcept;
  IterationOperator& operator=(IterationOperator&&) noexcept;

  Eigen::Index rows() const;
  Eigen::Index cols() const { return rows(); }
  /// y_out = A x_in (both of length rows()).
  void perform_op(const double* x_in, double* y_out) const;
  Eigen::VectorXd apply(const Eigen::VectorXd& x) const;

  struct Impl;  // defined in arnoldi.cc

 private:
  std::unique_ptr<Impl> impl_;
};

struct ArnoldiSpectrum {
  std::vector<Complex> eigenvalues; /**< the converged ones of largest modulus, sorted */
  double spectral_radius = 0.0;
  /// Backward error of the dominant Ritz pair, ||A v - lambda v|| / ||v|| (lambda is an exact
  /// eigenvalue of A + E with ||E||_2 that size), plus dim eps ||A v|| / ||v|| for the rounding
  /// of the products: the analogue of the dense route's dim eps ||A||_F (an eigenvalue bound for
  /// normal matrices, to first order).
  /// With two runs: the larger of their bounds and their difference in rho.
  double rho_uncertainty = 0.0;
  int dimension = 0;
  int requested = 0; /**< nev */
  int subspace = 0;  /**< ncv */
  long products = 0; /**< operator applications, the residual check included */
  long restarts = 0;
};

struct ArnoldiOptions {
  int eigenvalues = 6; /**< nev: eigenvalues of largest modulus wanted (the check run: nev + 2) */
  int subspace = 20;   /**< ncv: Krylov subspace size (the check run: 1.5 ncv; clamped to the dimension) */
  int max_restarts = 1000;  /**< per run */
  double tolerance = 1e-10; /**< Spectra's relative convergence tolerance of the Ritz values */
};

/// The eigenvalues of largest modulus of `m`'s iteration matrix, from two Arnoldi runs (different
/// start vectors and subspaces) that must agree on rho within their residual bounds: the result
/// is the larger, its uncertainty the largest of the two bounds and their difference.
/// NumericalError when Spectra does not converge or the runs disagree (never a partial answer),
/// InputError for dimensions below 8 (the dense route is for those) or T_iter / b so large that
/// the geometric weights underflow.
ArnoldiSpectrum arnoldi_spectrum(const IterationModel& m, const ArnoldiOptions& options = {});

}  // namespace oilc
