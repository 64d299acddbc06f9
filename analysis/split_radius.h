#pragma once
// Counting the roots of a split polynomial f(lambda) = lambda^n P(lambda) + Q(lambda) (P and Q of
// low degree, n large) outside a circle |lambda| = R without finding them: the certificate of the
// radius-only routes of the four-term and the mismatch polynomial (docs/lifted-model.md, "The
// spectral radius alone").
//
// On the circle f = lambda^n P (1 - w) with w = H / lambda^n, H = -Q / P. By the argument
// principle f has n + (zeros of P inside) + (winding of 1 - w about 0) zeros inside, and 1 - w
// winds only where w crosses the ray (1, infinity): where the phase psi(theta) = arg H - n theta
// is a multiple of 2 pi (a "phase point" of the circle) and |w| = |H| / R^n > 1. Where psi falls
// (|lambda H'/H| < n) every such crossing counts -1, so, with deg Q <= deg P,
//
//   roots of f outside R = zeros of P outside R + #{phase points with |H| > R^n}.
//
// The count goes over arcs of the circle: an arc on which a bound shows |H| < R^n holds no
// crossing, whatever its phase points; elsewhere psi is shown monotone, the phase points are
// located and |H| is evaluated at each. The zeros of P outside are n_P minus the winding of P,
// summed over the same arcs.
#include <complex>
#include <vector>

namespace oilc {

using Complex = std::complex<double>;

struct RadiusOnly {
  double spectral_radius = 0.0;
  bool certified = false; /**< by the root count; false: the all-roots route answered */
  double slack = 0.0;     /**< certified: no root has |mu| above spectral_radius (1 + slack) */
};

/// The relative slack of the radius-only certificates: no root has |lambda|^n above
/// rho (1 + slack). Eight times the rounding of |lambda|^n ((n + 4 log2 n) eps, as in
/// spectral_radius_uncertainty), at least 1e-12.
double radius_certificate_slack(int n);

/// The certificate may raise its level by up to this (relative) to decide a phase point that lies
/// within its rounding of the level.
inline constexpr double kLargestRaisedSlack = 1e-10;

/// lambda^n P + Q with P, Q given by their coefficients (ascending powers, extended precision,
/// complex for the turning plane), deg Q <= deg P, and P's leading coefficient not zero.
class SplitRootCounter {
 public:
  SplitRootCounter(int n, std::vector<std::complex<long double>> P, std::vector<std::complex<long double>> Q);

  struct Count {
    bool decided = false;
    int outside = 0;      /**< decided: the roots with |lambda| > R */
    double needed = 0.0;  /**< undecided by rounding: about how much (relative) the level must rise */
    long evaluations = 0; /**< points of the circle evaluated */
  };
  /// The roots outside |lambda| = R, R^n = level (R rounded to double; n log R in extended
  /// precision). Undecided where a phase point lies within its rounding of the level, psi cannot be
  /// shown monotone where it must be (a zero of P or Q within about R / n of the circle), or more
  /// than `max_evaluations` points would be needed.
  Count outside(double level, long max_evaluations = 4000) const;

  struct PhasePoint {
    double theta = 0.0;  /**< the angle on the circle */
    double excess = 0.0; /**< log |H| - n log R there: the root near it has |lambda|^n about level e^excess */
  };
  /// The phase points of the circle |lambda|^n = level with the largest |H|, best first: the best
  /// and every other within `tie` of it (in excess), at most `most`. A search, not a proof: the
  /// count above certifies what comes of it. Empty when the search runs out of evaluations.
  std::vector<PhasePoint> largest(double level, double tie, int most, long max_evaluations = 4000) const;

  /// A first guess of the same, cheaper: the phase points next to the highest local maxima of the
  /// excess along the circle (from the first partition's values and slopes, each maximum refined
  /// by the secant on the slope), the maxima within `tie` of the highest, at most `most` of them;
  /// two phase points per maximum (one for a maximum at 0 or pi on a phase point).
  std::vector<PhasePoint> peaks(double level, double tie, int most) const;

  int n() const { return n_; }

 private:
  struct Point;
  struct Arc;
  struct Circle;
  Point evaluate(double theta, double R, long double n_log_R, long double ap, long double aq,
                 bool precise) const;
  void bound(const Point& l, const Point& r, const Circle& circle, Arc& arc) const;
  int n_;
  std::vector<std::complex<long double>> P_, Q_;
  std::vector<Complex> Pd_, Qd_;       // the same in double (the arcs' bounds)
  std::vector<double> P_abs_, Q_abs_;  // |coefficients| (rounding bounds)
  bool real_ = false;                  // real coefficients: conjugate symmetry
  bool usable_ = false;                // degrees within the count's reach
};

}  // namespace oilc
