#pragma once
// The four-term characteristic polynomial of the step map M for constant gains (docs/lifted-model.md):
//
//   p(lambda) = (lambda - E)(lambda^n - c) - K lambda^n,   c = k_f - k_l,
//                                                          K = k_l zeta E w_n,
//
// derived from the eigenvector of the shift register M: u_m = lambda^m u_0 turns the two dense
// rows of M into (lambda - E) x = (lambda - E) S(lambda) u_0 - E w_n lambda^n u_0 and
// lambda^n = c + k_l zeta E w_n lambda^n / (lambda - E). With A = M^n, the n+1 eigenvalues of
// the iteration matrix are mu = lambda^n over the n+1 roots of p.
//
// In the plane with isotropic gains and R_Delta, the rotation's eigenvalues e^{+-i theta} make
// c and K complex (c e^{i theta}, K e^{i theta}); the iteration matrix in the frame of the
// iteration has the eigenvalues e^{-i theta} lambda^n and their conjugates.
#include <complex>
#include <string>
#include <vector>

#include "analysis/lifted_model.h"
#include "analysis/spectrum.h"
#include "analysis/split_radius.h"

namespace oilc {

struct FourTermPolynomial {
  int n = 1;
  double E = 0.0;             /**< e^{-k_xi T} */
  Complex c;                  /**< (k_f - k_l) e^{i theta} */
  Complex K;                  /**< k_l zeta E w_n e^{i theta} */
  Complex rotation{1.0, 0.0}; /**< e^{i theta}; the eigenvalues are lambda^n / rotation */

  /// p(lambda).
  Complex operator()(Complex lambda) const;
};

/// The polynomial for constant gains (k_f, k_l) with the analysis terminal; `turn_angle`
/// theta = Delta alpha for the isotropic planar model (0 for one axis).
FourTermPolynomial characteristic_polynomial(const WaypointInterval& w, int n, double kf, double kl,
                                             double turn_angle = 0.0);

struct PolynomialSpectrum {
  std::vector<Complex> roots;       /**< the n+1 roots lambda of p */
  std::vector<Complex> eigenvalues; /**< mu = lambda^n / rotation, eigenvalues of A */
  std::string method;               /**< closed-form | companion | newton | newton-log | homotopy | aberth */
  double max_backward_error = 0.0;  /**< max |p(lambda)| / (sum of |terms|) over the roots */
};

/// All n+1 roots, by Newton's method from the roots of the K = 0 polynomial (O(n)), checked a
/// posteriori (backward error, distinct roots, sum of roots = E + K); on failure by homotopy
/// continuation in K, then by Aberth-Ehrlich iteration (n <= 4096), else NumericalError.
/// Small n use the eigenvalues of the companion matrix.
PolynomialSpectrum polynomial_spectrum(const FourTermPolynomial& p);
/// The same; `backward_errors` false skips computing max_backward_error for the Newton
/// route (whose roots are then validated by convergence, distinctness and their sum).
PolynomialSpectrum polynomial_spectrum(const FourTermPolynomial& p, bool backward_errors);

/// Spectral radius alone (the same roots; no eigenvalue list is kept).
double polynomial_spectral_radius(const FourTermPolynomial& p);

/// The spectral radius at the cost of a few roots: Newton on the roots next to the largest
/// |H(lambda)| = |c (lambda - E) / (lambda - a)| along their circle (the same computation as the
/// all-roots route's for each of them), certified by counting the roots outside the circle
/// |lambda|^n = rho (1 + radius_certificate_slack(n)) (analysis/split_radius.h): none. Where a
/// root does not converge or the count is not zero or not decided, polynomial_spectral_radius
/// answers (certified false). Small n (the companion matrix) and c = 0 go there directly.
RadiusOnly radius_only(const FourTermPolynomial& p);

/// The certificate of radius_only on its own: true when the count shows that no root of p has
/// |lambda|^n above `level` (> 0); false when one may (a phase point of the circle |lambda|^n =
/// level with |H| at or above it, within rounding), or the count cannot be decided there.
bool no_root_above(const FourTermPolynomial& p, double level);

/// Numerical uncertainty of every |mu| = |lambda|^n from the roots' backward errors: to first
/// order a root moves by eta S / |p'(lambda)| (eta its backward error, at least eps; S the sum of
/// the moduli of p's terms), which |lambda|^n multiplies by n |lambda|^{n-1}; plus the rounding
/// of lambda itself and of the power (about (n + 4 log2 n) eps relative), times a safety factor
/// of 2. Returns the largest absolute uncertainty over the roots, a bound on the error of
/// max |mu| (|max a - max b| <= max |a - b|). A double root (p' = 0) gets the sqrt(eta) of a
/// root of multiplicity two.
double spectral_radius_uncertainty(const FourTermPolynomial& p, const std::vector<Complex>& roots);

}  // namespace oilc
