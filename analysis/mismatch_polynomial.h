#pragma once
// The characteristic polynomial of the mismatched step map for constant gains, and its roots:
// the fast route of the mismatch model (docs/robustness.md derives it).
//
// With u_m = lambda^m u_0 on the shift register and Y = (lambda I - Phi)^{-1} (Gamma_0 +
// lambda Gamma_1 + lambda S(lambda) Gamma_2) u_0, the learning row gives
//   chi(lambda) = D (lambda^n - k_f) + k_l [N_0 + lambda N_1 + lambda S N_2 + (d_u + d_r S) D],
// D = det(lambda I - Phi), N_i = C adj(lambda I - Phi) Gamma_i, S(lambda) = sum_m w_m lambda^m
// the learned-DCM weights. With the geometric weights of the analysis terminal,
// (1 - gamma lambda) S = s_0 + s_1 lambda + s_n lambda^n, so
//   (1 - gamma lambda) chi(lambda) = lambda^n P(lambda) + Q(lambda)
// with P and Q of degree P_plant + 1: n + P_plant + 1 roots, of which lambda = 1/gamma (outside
// the unit circle) comes from the factor and is not an eigenvalue. The eigenvalues of the
// iteration matrix are mu = lambda^n over the other n + P_plant roots.
#include <vector>

#include "analysis/mismatch_model.h"
#include "analysis/spectrum.h"
#include "analysis/split_radius.h"

namespace oilc {

struct SplitPolynomial {
  int n = 1;
  std::vector<double> P; /**< coefficients, ascending powers */
  std::vector<double> Q; /**< coefficients, ascending powers */
  /// The same in extended precision: the plant's poles cluster near 1, where the monomial
  /// coefficients cancel, so the roots are polished against these.
  std::vector<long double> P_extended, Q_extended;
  double spurious = 1.0; /**< 1/gamma, the root the factor (1 - gamma lambda) adds */

  Complex operator()(Complex lambda) const; /**< lambda^n P(lambda) + Q(lambda) */
  int degree() const;
};

/// The polynomial of the step map of `block` for constant gains (analysis terminal).
SplitPolynomial mismatch_polynomial(const PlantBlock& block, const WaypointInterval& w, int n, double kf,
                                    double kl);

/// The parts of that polynomial that depend on the plant block alone, not on n or the gains:
/// D = det(lambda I - Phi) and N_i = C adj(lambda I - Phi) Gamma_i (from the eigenvalues of the
/// block's matrices, in extended precision: most of the polynomial's cost), and the feed-through.
struct PlantPolynomials {
  std::vector<long double> D;    /**< ascending powers, monic */
  std::vector<long double> N[3]; /**< ascending powers */
  double d_u = 0.0, d_r = 0.0;
};
PlantPolynomials plant_polynomials(const PlantBlock& block);

/// The same polynomial from the plant's parts (the same numbers as from the block).
SplitPolynomial mismatch_polynomial(const PlantPolynomials& plant, const WaypointInterval& w, int n,
                                    double kf, double kl);

/// det(lambda I - M) of the same step map, evaluated from the polynomial (for tests).
Complex mismatch_characteristic_value(const SplitPolynomial& p, const WaypointInterval& w, Complex lambda);

/// The n + P_plant roots that are eigenvalues of the step map, by Aberth-Ehrlich iteration
/// from guesses on the circle |lambda|^n |P| = |Q| and at the roots of P and Q, validated a
/// posteriori (backward error, the sum of the roots, the spurious root found and removed).
/// NumericalError when the validation fails; callers fall back to the dense route.
std::vector<Complex> mismatch_polynomial_roots(const SplitPolynomial& p);

/// The same, the iteration started from `warm` (what a call returned for a neighbouring
/// polynomial, e.g. the next point of a grid of plants) instead of the Newton polygon's guesses
/// when the two match in the number of roots and of exact zeros (else the polygon's guesses).
/// The validation is the same; a failure is a NumericalError as above.
std::vector<Complex> mismatch_polynomial_roots(const SplitPolynomial& p, const std::vector<Complex>& warm);

/// The spectral radius alone (the largest |mu| over the eigenvalue roots) at the cost of a few
/// roots: Newton from the phase points next to the highest maxima of |H| = |Q / P| along the
/// circle (mu = lambda^n = H(lambda) at a root), each root polished as mismatch_polynomial_roots
/// polishes it, certified by counting the roots outside |lambda|^n = rho (1 + slack)
/// (analysis/split_radius.h): only the spurious root 1/gamma, or none when it lies inside. Where
/// the count finds more, the roots above are searched for and counted again; where it cannot be
/// decided, or for n below kRadiusOnlyMinWaypoints, the all-roots route answers (certified false;
/// its NumericalError passes through; above kAllRootsMaxDegree a NumericalError), warm-started from `warm`
/// when that is given and not empty (cold where the warm start fails), and leaves its roots there.
RadiusOnly radius_only(const SplitPolynomial& p, std::vector<Complex>* warm = nullptr);

/// The largest |mu| over all eigenvalue roots (mismatch_polynomial_roots, warm-started from `warm` as
/// radius_only does): the route radius_only falls back to.
double all_roots_spectral_radius(const SplitPolynomial& p, std::vector<Complex>* warm = nullptr);

/// radius_only falls back to all roots only up to this degree (the Aberth iteration is O(N^2) per
/// sweep: about a second at N = 4000); beyond, an undecided count is a NumericalError.
inline constexpr int kAllRootsMaxDegree = 4000;

/// Below this n the all-roots route is cheap and the phase points are not dense enough for the count.
inline constexpr int kRadiusOnlyMinWaypoints = 32;
/// Phase points of maxima of |H| within this of the highest (in log |H|) are candidates.
inline constexpr double kPeakTie = 0.05;

}  // namespace oilc
