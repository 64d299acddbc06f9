#include "analysis/spectrum_routes.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "analysis/arnoldi.h"
#include "analysis/characteristic_polynomial.h"
#include "analysis/mismatch_model.h"
#include "analysis/mismatch_polynomial.h"
#include "model/choice_names.h"
#include "model/errors.h"
#include "model/limits.h"

namespace oilc {

namespace {
constexpr SpectrumMethod kMethods[] = {SpectrumMethod::kAuto, SpectrumMethod::kDense,
                                       SpectrumMethod::kPolynomial, SpectrumMethod::kArnoldi};
}  // namespace

const std::vector<std::string>& spectrum_method_names() {
  static const std::vector<std::string> names = {"auto", "dense", "poly", "arnoldi"};
  return names;
}

const char* spectrum_method_name(SpectrumMethod method) {
  for (size_t i = 0; i < std::size(kMethods); ++i)
    if (kMethods[i] == method) return spectrum_method_names()[i].c_str();
  return spectrum_method_names().front().c_str();
}

SpectrumMethod parse_spectrum_method(const std::string& parameter, const std::string& text) {
  for (size_t i = 0; i < std::size(kMethods); ++i)
    if (spectrum_method_names()[i] == text) return kMethods[i];
  throw InputError(parameter,
                   "must be one of " + choice_list(spectrum_method_names()) + ", got '" + text + "'");
}

namespace {
// The polynomial routes assume the unfiltered learning step u_{k+n} = k_f u_k - k_l e_k.
constexpr const char* kQFilterNoPolynomial =
    "the Q-filter (--q-filter > 0) changes the learning step the polynomials are derived for; "
    "use --method dense (or auto)";
}  // namespace

bool polynomial_route_applies(const IterationModel& m, std::string* why_not) {
  auto no = [&](const char* why) {
    if (why_not) *why_not = why;
    return false;
  };
  if (!m.plant.is_nominal()) return no("the plant is not the learner's model (mismatch model)");
  if (m.q_filter != 0) return no(kQFilterNoPolynomial);
  if (!m.constant_gains()) return no("k_f varies between SS and DS: A has no four-term polynomial");
  if (m.terminal != TerminalAnchor::kAnalysis) return no("the printed terminal changes the polynomial");
  if (m.needs_plane() && m.turn_angle != 0.0 && m.kl_sagittal != m.kl_lateral) {
    return no("per-axis gains with R_Delta couple the axes");
  }
  if (why_not) *why_not = "";
  return true;
}

namespace {

// The polynomials whose roots make up the spectrum: one for one axis, two for two axes
// (uncoupled per-axis gains, or the conjugate rotation modes of an isotropic plane).
std::vector<FourTermPolynomial> polynomials(const IterationModel& m) {
  const WaypointInterval w = waypoint_interval(m.waypoint_duration(), m.b, m.kxi);
  if (!m.needs_plane()) return {characteristic_polynomial(w, m.n, m.kf_ss, m.kl_lateral)};
  if (m.turn_angle == 0.0) {
    return {characteristic_polynomial(w, m.n, m.kf_ss, m.kl_sagittal),
            characteristic_polynomial(w, m.n, m.kf_ss, m.kl_lateral)};
  }
  return {characteristic_polynomial(w, m.n, m.kf_ss, m.kl_lateral, m.turn_angle),
          characteristic_polynomial(w, m.n, m.kf_ss, m.kl_lateral, -m.turn_angle)};
}

// Without turning the two axes of a mismatched plane do not interact (diagonal learning gain,
// one plant per axis): the spectrum is the union of the two one-axis spectra, at an eighth of
// the dense work.
bool axes_decouple(const IterationModel& m) {
  return !m.plant.is_nominal() && m.needs_plane() && m.turn_angle == 0.0;
}

// The dense route's uncertainty of any eigenvalue: dim eps ||A||_F, a backward-stable QR
// algorithm's backward error (exact for normal matrices, to first order).
double dense_uncertainty(const Eigen::MatrixXd& A) {
  return static_cast<double>(A.rows()) * std::numeric_limits<double>::epsilon() * A.norm();
}

std::vector<Complex> dense_spectrum(const IterationModel& m, double* uncertainty = nullptr) {
  if (!axes_decouple(m)) {
    const Eigen::MatrixXd A = build_iteration_matrix(m);
    if (uncertainty) *uncertainty = dense_uncertainty(A);
    return dense_eigenvalues(A);
  }
  std::vector<Complex> out;
  if (uncertainty) *uncertainty = 0.0;
  for (bool sagittal : {true, false}) {
    const Eigen::MatrixXd A = mismatch_iteration_matrix(lifted_spec(m, sagittal), m.plant);
    if (uncertainty) *uncertainty = std::max(*uncertainty, dense_uncertainty(A));
    const std::vector<Complex> e = dense_eigenvalues(A);
    out.insert(out.end(), e.begin(), e.end());
  }
  return out;
}

// The largest plant block whose characteristic polynomials are computed from eigenvalues.
constexpr int kMaxPolynomialPlantStates = 24;

bool mismatch_polynomial_applies(const IterationModel& m, std::string* why_not) {
  auto no = [&](const std::string& why) {
    *why_not = why;
    return false;
  };
  if (m.plant.is_nominal()) return no("nominal plant");
  if (m.q_filter != 0) return no(kQFilterNoPolynomial);
  if (!m.constant_gains()) return no("k_f varies between SS and DS: no polynomial for the product");
  if (m.terminal != TerminalAnchor::kAnalysis) return no("the printed terminal changes the polynomial");
  if (m.needs_plane() && m.turn_angle != 0.0) return no("turning couples the axes of the mismatched plane");
  const long states = iteration_matrix_dimension(m) / (m.needs_plane() ? 2 : 1) - m.n;
  if (states > kMaxPolynomialPlantStates) return no("more than 24 plant states (a long delay)");
  return true;
}

using Route = SpectrumRoute;

bool dense_route_fits(long dimension) {
  try {
    require_dense_route_fits(dimension);
    return true;
  } catch (const ResourceLimitError&) {
    return false;
  }
}

}  // namespace

SpectrumRoute spectrum_route(const IterationModel& m, SpectrumMethod method, std::string* reason) {
  std::string ignored;
  if (reason == nullptr) reason = &ignored;
  std::string why_not;
  const bool mismatch = !m.plant.is_nominal();
  const bool applies =
      mismatch ? mismatch_polynomial_applies(m, &why_not) : polynomial_route_applies(m, &why_not);
  const Route poly = mismatch ? Route::kMismatch : Route::kFourTerm;
  switch (method) {
    case SpectrumMethod::kDense:
      *reason = "requested";
      return Route::kDense;
    case SpectrumMethod::kPolynomial:
      if (!applies) throw InputError("method", "poly does not apply: " + why_not);
      *reason = "requested";
      return poly;
    case SpectrumMethod::kArnoldi:
      *reason = "requested";
      return Route::kArnoldi;
    case SpectrumMethod::kAuto: {
      if (applies) {
        *reason = mismatch ? "auto: constant gains, mismatch polynomial lambda^n P - Q"
                           : "auto: constant gains, four-term characteristic polynomial";
        return poly;
      }
      const long dim = iteration_matrix_dimension(m);
      if (dim >= kArnoldiMinDimension) {
        *reason = "auto: " + why_not + "; dimension " + std::to_string(dim) +
                  " >= " + std::to_string(kArnoldiMinDimension) + ": matrix-free Arnoldi";
        return Route::kArnoldi;
      }
      *reason = "auto: " + why_not;
      return Route::kDense;
    }
  }
  return Route::kDense;
}

namespace {

// The automatic route falls back to the dense route only where the matrix fits and the solve is
// quick (at most about a minute and a half: kAutoDenseFallbackMaxDimension); else the failure
// that led there stands, with the explicit route to ask for.
void require_quick_dense_fallback(long dim, const std::string& failure) {
  if (!dense_route_fits(dim) || dim > kAutoDenseFallbackMaxDimension) {
    throw NumericalError(failure + "; the dense route at dimension " + std::to_string(dim) +
                         " would take minutes: run it explicitly with --method dense");
  }
}

// The plant's parts of the mismatch polynomial (the eigenvalues of its blocks, most of the cost of a
// radius) for the plants met last on this thread: a map over gains (region --robust, tune with a
// box) meets the same plants of the box in every cell. The same numbers as recomputed.
struct PlantKey {
  PlantMismatch plant;
  double T, b, kxi;
  ErrorSignal mode;
  bool operator==(const PlantKey& o) const {
    const PlantMismatch &p = plant, &q = o.plant;
    return p.mass_error == q.mass_error && p.height_error == q.height_error &&
           p.actuation_lag == q.actuation_lag && p.delay_samples == q.delay_samples &&
           p.measurement == q.measurement && p.lowpass_cutoff == q.lowpass_cutoff &&
           p.sample_time == q.sample_time && T == o.T && b == o.b && kxi == o.kxi && mode == o.mode;
  }
};
struct PlantKeyHash {
  size_t operator()(const PlantKey& k) const {
    size_t h = 0;
    auto mix = [&h](double v) { h = h * 1000003u ^ std::hash<double>()(v); };
    for (double v : {k.plant.mass_error, k.plant.height_error, k.plant.actuation_lag, k.plant.lowpass_cutoff,
                     k.plant.sample_time, k.T, k.b, k.kxi})
      mix(v);
    mix(k.plant.delay_samples);
    mix(static_cast<double>(k.plant.measurement) + 8.0 * static_cast<double>(k.mode));
    return h;
  }
};
constexpr size_t kPlantCacheSize = 4096;

std::atomic<bool> radius_only_routes{true};

const PlantPolynomials& plant_polynomials_of(const IterationModel& m, const WaypointInterval& w) {
  thread_local std::unordered_map<PlantKey, PlantPolynomials, PlantKeyHash> cache;
  if (!radius_only_routes) cache.clear();  // as before the radius-only routes: every plant anew
  const PlantKey key{m.plant, w.T, w.b, w.kxi, m.mode};
  const auto found = cache.find(key);
  if (found != cache.end()) return found->second;
  if (cache.size() >= kPlantCacheSize) cache.clear();
  return cache.emplace(key, plant_polynomials(plant_block(m.plant, w, m.mode))).first->second;
}

// The spectral radius of the mismatched loop by the radius-only route, axis by axis (the roots of
// its fallbacks warm-started from and left in `cache` when given; NumericalError when the root
// finder's validation fails).
double mismatch_radius(const IterationModel& m, RootCache* cache = nullptr) {
  const WaypointInterval w = waypoint_interval(m.waypoint_duration(), m.b, m.kxi);
  const PlantPolynomials& plant = plant_polynomials_of(m, w);
  std::vector<double> gains{m.kl_lateral};
  if (m.needs_plane()) gains.insert(gains.begin(), m.kl_sagittal);
  if (cache != nullptr && cache->roots.size() != gains.size()) cache->roots.assign(gains.size(), {});
  double rho = 0.0;
  for (size_t axis = 0; axis < gains.size(); ++axis) {
    const SplitPolynomial p = mismatch_polynomial(plant, w, m.n, m.kf_ss, gains[axis]);
    std::vector<Complex>* warm = cache != nullptr ? &cache->roots[axis] : nullptr;
    rho = std::max(
        rho, radius_only_routes ? radius_only(p, warm).spectral_radius : all_roots_spectral_radius(p, warm));
  }
  return rho;
}

// The eigenvalues mu = lambda^n of the mismatched loop, axis by axis (NumericalError when the
// root finder's validation fails).
std::vector<Complex> mismatch_polynomial_spectrum(const IterationModel& m) {
  const WaypointInterval w = waypoint_interval(m.waypoint_duration(), m.b, m.kxi);
  const PlantBlock block = plant_block(m.plant, w, m.mode);
  std::vector<double> gains{m.kl_lateral};
  if (m.needs_plane()) gains.insert(gains.begin(), m.kl_sagittal);
  std::vector<Complex> out;
  for (double kl : gains) {
    for (Complex lambda : mismatch_polynomial_roots(mismatch_polynomial(block, w, m.n, m.kf_ss, kl))) {
      out.push_back(std::polar(std::pow(std::abs(lambda), m.n), m.n * std::arg(lambda)));
    }
  }
  return out;
}

}  // namespace

SpectrumReport analyse_spectrum(const IterationModel& m, const SpectrumOptions& o) {
  validate(m);
  SpectrumReport r;
  Route route = spectrum_route(m, o.method, &r.reason);
  const long dim = iteration_matrix_dimension(m);
  std::optional<Eigen::MatrixXd> A;
  if (route == Route::kMismatch) {
    try {
      r.eigenvalues = mismatch_polynomial_spectrum(m);
      r.method = "poly (mismatch, aberth)";
      // No backward error comes out of that route: a heuristic of the dense route's size.
      r.rho_uncertainty = static_cast<double>(dim) * std::numeric_limits<double>::epsilon() *
                          std::max(1.0, spectral_radius(r.eigenvalues));
    } catch (const NumericalError& e) {
      if (o.method == SpectrumMethod::kPolynomial) throw;
      // Large: matrix-free first (the dense route would take many minutes there).
      route = dim >= kArnoldiMinDimension ? Route::kArnoldi : Route::kDense;
      r.reason = std::string("auto: the mismatch polynomial failed its validation (") + e.what() + "), " +
                 (route == Route::kArnoldi ? "matrix-free Arnoldi" : "dense");
    }
  }
  if (route == Route::kArnoldi) {
    try {
      const ArnoldiSpectrum a = arnoldi_spectrum(m);
      r.eigenvalues = a.eigenvalues;
      r.rho_uncertainty = a.rho_uncertainty;
      r.method = "arnoldi (Spectra, " + std::to_string(a.eigenvalues.size()) + " of " +
                 std::to_string(a.dimension) + " eigenvalues)";
    } catch (const NumericalError& e) {
      if (o.method == SpectrumMethod::kArnoldi && dense_route_fits(dim)) {
        // Asked for explicitly: no fallback, but the route that answers is named.
        throw NumericalError(std::string(e.what()) + "; the dense route applies at dimension " +
                             std::to_string(dim) + ": use --method dense (or auto)");
      }
      if (o.method == SpectrumMethod::kArnoldi || !dense_route_fits(dim)) throw;  // never a partial answer
      require_quick_dense_fallback(dim, r.reason + "; the Arnoldi iteration failed (" + e.what() + ")");
      // auto: the dense route, which fits.
      r.reason += std::string("; the Arnoldi iteration failed (") + e.what() + "), dense";
      route = Route::kDense;
    }
  }
  if (route == Route::kFourTerm) {
    std::string finder;
    for (const FourTermPolynomial& p : polynomials(m)) {
      const PolynomialSpectrum s = polynomial_spectrum(p);
      r.eigenvalues.insert(r.eigenvalues.end(), s.eigenvalues.begin(), s.eigenvalues.end());
      r.rho_uncertainty = std::max(r.rho_uncertainty, spectral_radius_uncertainty(p, s.roots));
      if (finder.find(s.method) == std::string::npos) finder += (finder.empty() ? "" : "+") + s.method;
    }
    r.method = "poly (" + finder + ")";
  } else if (route == Route::kDense) {
    require_dense_route_fits(dim);
    if (axes_decouple(m)) {
      r.eigenvalues = dense_spectrum(m, &r.rho_uncertainty);
      r.method = "dense (two decoupled axes)";
    } else {
      A = build_iteration_matrix(m);
      r.eigenvalues = dense_eigenvalues(*A);
      r.rho_uncertainty = dense_uncertainty(*A);
      r.method = "dense";
    }
  }
  sort_by_modulus(r.eigenvalues);
  r.spectral_radius = spectral_radius(r.eigenvalues);
  r.marginal = is_marginal(r.spectral_radius, r.rho_uncertainty);
  if (o.norms && route != Route::kArnoldi) {  // the matrix-free route does not build A
    try {
      require_dense_route_fits(dim);
      if (!A) A = build_iteration_matrix(m);
      r.norm2 = norm2(*A);
      // With rho >= 1 the powers grow without bound: there is no peak to report.
      if (r.spectral_radius < 1.0) r.transient = transient_peak(*A, o.max_power);
    } catch (const ResourceLimitError&) {
      // The matrix is too large to hold: the norms stay absent and the caller says so.
    }
  }
  return r;
}

namespace {

// The automatic route's fallback once a faster route failed with `failure`: matrix-free Arnoldi
// for a large matrix (unless that is what failed), then the dense route where that is quick
// (require_quick_dense_fallback).
double fallback_spectral_radius(const IterationModel& m, bool arnoldi_failed, std::string failure) {
  const long dim = iteration_matrix_dimension(m);
  if (!arnoldi_failed && dim >= kArnoldiMinDimension) {
    try {
      return arnoldi_spectrum(m).spectral_radius;
    } catch (const NumericalError& e) {
      failure += std::string("; the Arnoldi iteration failed (") + e.what() + ")";
    }
  }
  require_quick_dense_fallback(dim, failure);
  return spectral_radius(dense_spectrum(m));
}

}  // namespace

double spectral_radius_of(const IterationModel& m, SpectrumMethod method) {
  validate(m);
  std::string reason;
  switch (spectrum_route(m, method, &reason)) {
    case Route::kFourTerm: {
      // The radius-only route: a few roots and their count (or, uncertified, all roots).
      double r = 0.0;
      for (const FourTermPolynomial& p : polynomials(m))
        r = std::max(r, radius_only_routes ? radius_only(p).spectral_radius : polynomial_spectral_radius(p));
      return r;
    }
    case Route::kMismatch:
      try {
        return mismatch_radius(m);
      } catch (const NumericalError& e) {
        if (method == SpectrumMethod::kPolynomial) throw;
        return fallback_spectral_radius(m, false, e.what());
      }
    case Route::kArnoldi:
      try {
        return arnoldi_spectrum(m).spectral_radius;
      } catch (const NumericalError& e) {
        if (method == SpectrumMethod::kArnoldi || !dense_route_fits(iteration_matrix_dimension(m))) throw;
        return fallback_spectral_radius(m, true, e.what());
      }
    case Route::kDense:
      break;
  }
  return spectral_radius(dense_spectrum(m));
}

double spectral_radius_of(const IterationModel& m, RootCache& cache) {
  validate(m);
  std::string reason;
  if (spectrum_route(m, SpectrumMethod::kAuto, &reason) != Route::kMismatch) {
    cache.roots.clear();
    return spectral_radius_of(m);
  }
  try {
    return mismatch_radius(m, &cache);
  } catch (const NumericalError& e) {
    cache.roots.clear();
    return fallback_spectral_radius(m, false, e.what());
  }
}

void use_radius_only_routes(bool on) { radius_only_routes = on; }

bool is_marginal(double rho, double uncertainty) { return std::abs(rho - 1.0) <= uncertainty; }

RadiusEstimate spectral_radius_estimate(const IterationModel& m, SpectrumMethod method) {
  RadiusEstimate e;
  e.rho = spectral_radius_of(m, method);
  e.uncertainty = std::numeric_limits<double>::quiet_NaN();
  if (std::abs(e.rho - 1.0) <= kMarginalScreen) {
    SpectrumOptions o;
    o.method = method;
    o.norms = false;
    const SpectrumReport r = analyse_spectrum(m, o);
    e.rho = r.spectral_radius;
    e.uncertainty = r.rho_uncertainty;
    e.marginal = r.marginal;
  }
  return e;
}

}  // namespace oilc
