#include "sweeps/locus.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/characteristic_polynomial.h"
#include "analysis/spectrum_routes.h"
#include "io/atomic_file.h"
#include "io/model_json.h"
#include "model/choice_names.h"
#include "model/errors.h"
#include "oilc_version.h"
#include "sweeps/boundary.h"
#include "sweeps/progress.h"

namespace oilc {

LocusParameter parse_locus_parameter(const std::string& name, const std::string& text) {
  // In the order of kLocusParameterChoices.
  constexpr LocusParameter kValues[] = {LocusParameter::kLearningGain, LocusParameter::kForgettingFactor,
                                        LocusParameter::kIterationDuration};
  return kValues[choice_index(name, text, kLocusParameterChoices)];
}
namespace {

struct Snapshot {
  std::vector<Complex> track;  // the space where branches are matched (lambda or mu)
  std::vector<Complex> mu;     // eigenvalues of A, same order
};

bool track_roots(const LocusSpec& s, const IterationModel& m) {
  if (s.method == SpectrumMethod::kDense) return false;
  const bool poly = polynomial_route_applies(m) && !m.needs_plane();
  if (s.method == SpectrumMethod::kPolynomial && !poly) {
    throw InputError("method", "poly needs constant gains and one axis for a locus");
  }
  return poly;
}

Snapshot snapshot(const LocusSpec& s, double p) {
  const IterationModel m = locus_model(s, p);
  Snapshot out;
  if (track_roots(s, m)) {
    // Track the roots lambda of the step-map polynomial: they stay about 2 pi / n apart even
    // where the eigenvalues mu = lambda^n of A cluster.
    const WaypointInterval w = waypoint_interval(m.waypoint_duration(), m.b, m.kxi);
    const PolynomialSpectrum ps =
        polynomial_spectrum(characteristic_polynomial(w, m.n, m.kf_ss, m.kl_lateral), false);
    out.track = ps.roots;
    out.mu = ps.eigenvalues;
  } else {
    out.mu = dense_eigenvalues(build_iteration_matrix(m));
    out.track = out.mu;
  }
  return out;
}

// Nearest-neighbour matching that is provably the unique optimum: every point moved less than
// a third of its distance to its nearest other point, and the map is a bijection.
bool nearest_assignment(const std::vector<Complex>& a, const std::vector<Complex>& b,
                        std::vector<int>& perm) {
  const size_t m = a.size();
  perm.assign(m, -1);
  std::vector<char> used(m, 0);
  for (size_t i = 0; i < m; ++i) {
    double sep = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < m; ++k) {
      if (k != i) sep = std::min(sep, std::abs(a[i] - a[k]));
    }
    size_t best = 0;
    double bd = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < m; ++j) {
      const double d = std::abs(a[i] - b[j]);
      if (d < bd) {
        bd = d;
        best = j;
      }
    }
    if (used[best] || !(bd < sep / 3.0)) return false;
    used[best] = 1;
    perm[i] = static_cast<int>(best);
  }
  return true;
}

Snapshot reorder(const Snapshot& s, const std::vector<int>& perm) {
  Snapshot out;
  out.track.resize(perm.size());
  out.mu.resize(perm.size());
  for (size_t i = 0; i < perm.size(); ++i) {
    out.track[i] = s.track[static_cast<size_t>(perm[i])];
    out.mu[i] = s.mu[static_cast<size_t>(perm[i])];
  }
  return out;
}

double max_modulus(const Snapshot& s) {
  double m = 0.0;
  for (const Complex& z : s.mu) m = std::max(m, std::abs(z));
  return m;
}

// Every parameter value whose spectrum was computed, with max |mu| - 1 there: the crossings are
// searched between consecutive ones (steps and refinements alike).
using Probes = std::vector<std::pair<double, double>>;

// `done`: the steps tracked before this one, for LocusSpec::on_work (called after every spectrum:
// the halvings of one step can take long).
Snapshot advance(const LocusSpec& s, double pa, const Snapshot& a, double pb, int depth, LocusResult& r,
                 Probes& probes, int done) {
  const Snapshot b = snapshot(s, pb);
  ++r.spectra;
  if (s.on_work) s.on_work(r.spectra, done);
  probes.emplace_back(pb, max_modulus(b) - 1.0);
  if (b.track.size() != a.track.size()) throw NumericalError("locus: spectrum size changed");
  std::vector<int> perm;
  if (nearest_assignment(a.track, b.track, perm)) return reorder(b, perm);
  if (depth < s.max_refinement) {
    ++r.refinements;
    const double mid = 0.5 * (pa + pb);
    const Snapshot m = advance(s, pa, a, mid, depth + 1, r, probes, done);
    const Snapshot bb = advance(s, mid, m, pb, depth + 1, r, probes, done);
    return bb;
  }
  ++r.hungarian_assignments;
  std::vector<std::vector<double>> cost(a.track.size(), std::vector<double>(b.track.size()));
  for (size_t i = 0; i < a.track.size(); ++i) {
    for (size_t j = 0; j < b.track.size(); ++j) cost[i][j] = std::norm(a.track[i] - b.track[j]);
  }
  return reorder(b, optimal_assignment(cost));
}

}  // namespace

IterationModel locus_model(const LocusSpec& s, double v) {
  IterationModel m = s.base;
  switch (s.over) {
    case LocusParameter::kLearningGain:
      return with_free_gain(s.base, FreeGain::kLearningGain, v);
    case LocusParameter::kForgettingFactor:
      return with_free_gain(s.base, FreeGain::kForgettingFactor, v);
    case LocusParameter::kIterationDuration:
      m.t_iter = v;
      break;
  }
  return m;
}

std::vector<int> optimal_assignment(const std::vector<std::vector<double>>& cost) {
  // Hungarian algorithm with potentials (rows 1..m, columns 1..m; index 0 is a sentinel).
  const int m = static_cast<int>(cost.size());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(m + 1, 0.0), v(m + 1, 0.0), minv(m + 1);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);
  std::vector<char> used(m + 1);
  for (int i = 1; i <= m; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = cost[i0 - 1][j - 1] - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0);
  }
  std::vector<int> result(m);
  for (int j = 1; j <= m; ++j) result[p[j] - 1] = j - 1;
  return result;
}

LocusResult compute_locus(const LocusSpec& s) {
  require_int_in_range("steps", s.steps, 2, 10000000);
  require_finite("from", s.from);
  require_finite("to", s.to);
  if (!(s.to > s.from)) throw InputError("range", "needs FROM < TO");
  validate(locus_model(s, s.from));
  validate(locus_model(s, s.to));
  LocusResult r;
  r.method = track_roots(s, locus_model(s, s.from)) ? "poly, tracked in the roots lambda of p"
                                                    : "dense, tracked in the eigenvalues of A";
  for (int k = 0; k < s.steps; ++k) {
    r.parameters.push_back(k == s.steps - 1 ? s.to : s.from + (s.to - s.from) * k / (s.steps - 1));
  }
  Snapshot cur = snapshot(s, r.parameters[0]);
  r.spectra = 1;
  Probes probes = {{r.parameters[0], max_modulus(cur) - 1.0}};
  r.branches.assign(cur.mu.size(), {});
  auto record = [&](const Snapshot& sn) {
    int best = 0;
    for (size_t b = 0; b < sn.mu.size(); ++b) {
      r.branches[b].push_back(sn.mu[b]);
      if (std::abs(sn.mu[b]) > std::abs(sn.mu[static_cast<size_t>(best)])) best = static_cast<int>(b);
    }
    r.max_branch.push_back(best);
  };
  record(cur);
  Progress progress(std::cerr, "oilc locus", s.steps, s.progress);
  for (int k = 1; k < s.steps; ++k) {
    cur = advance(s, r.parameters[k - 1], cur, r.parameters[k], 0, r, probes, k);
    record(cur);
    progress.set_done(k + 1);
  }
  progress.finish();
  // Crossings of the maximum-eigenvalue locus: sign changes of rho - 1 between consecutive
  // parameter values with a spectrum (the steps, the refinements and, for a coarse locus, at
  // least kLocusCrossingScan evenly spaced values), then bisection of rho(p) - 1. Two crossings
  // between neighbouring values are not seen: the largest gap is reported.
  auto f = [&](double p) { return spectral_radius_of(locus_model(s, p), s.method) - 1.0; };
  if (s.steps < kLocusCrossingScan) {
    for (int k = 1; k + 1 < kLocusCrossingScan; ++k) {
      const double p = s.from + (s.to - s.from) * k / (kLocusCrossingScan - 1);
      probes.emplace_back(p, f(p));
    }
  }
  std::sort(probes.begin(), probes.end());
  probes.erase(std::unique(probes.begin(), probes.end(),
                           [](const auto& a, const auto& b) { return a.first == b.first; }),
               probes.end());
  r.crossing_probes = static_cast<long>(probes.size());
  for (size_t k = 0; k + 1 < probes.size(); ++k) {
    r.crossing_gap = std::max(r.crossing_gap, probes[k + 1].first - probes[k].first);
    const double ra = probes[k].second, rb = probes[k + 1].second;
    if ((ra < 0) == (rb < 0)) continue;
    const double p = bisect_sign_change(f, probes[k].first, probes[k + 1].first, s.crossing_tolerance);
    SpectrumOptions o;
    o.method = s.method;
    o.norms = false;
    const SpectrumReport sr = analyse_spectrum(locus_model(s, p), o);
    const double residual = std::abs(std::abs(sr.eigenvalues.front()) - 1.0);
    if (!(residual <= s.crossing_residual)) {
      std::ostringstream msg;
      msg.precision(12);
      msg << "locus: could not resolve the crossing of the unit circle between "
          << locus_parameter_name(s.over) << " = " << probes[k].first << " and " << probes[k + 1].first
          << ": the bisection ends at " << p << " with |lambda| = " << std::abs(sr.eigenvalues.front())
          << " (more than " << s.crossing_residual << " from 1); use more --steps or a narrower range";
      throw NumericalError(msg.str());
    }
    r.crossings.push_back({p, sr.eigenvalues.front(), ra < 0});
  }
  return r;
}

const char* locus_parameter_name(LocusParameter p) {
  switch (p) {
    case LocusParameter::kLearningGain:
      return "kl";
    case LocusParameter::kForgettingFactor:
      return "kf";
    case LocusParameter::kIterationDuration:
      return "t_iter";
  }
  return "";
}

void write_locus_csv(const LocusSpec& spec, const LocusResult& r, const std::string& path) {
  AtomicFileSet files;  // the CSV and its sidecar replace the old pair together, or neither does
  files.add(path, [&](std::ostream& os) {
    os << locus_parameter_name(spec.over) << ",branch,re,im,abs,is_max\n";
    char buf[160];
    for (size_t k = 0; k < r.parameters.size(); ++k) {
      for (size_t b = 0; b < r.branches.size(); ++b) {
        const Complex z = r.branches[b][k];
        if (!std::isfinite(z.real()) || !std::isfinite(z.imag()))
          throw NumericalError("locus: non-finite eigenvalue");
        std::snprintf(buf, sizeof buf, "%.17g,%zu,%.17g,%.17g,%.17g,%d\n", r.parameters[k], b, z.real(),
                      z.imag(), std::abs(z), static_cast<int>(b) == r.max_branch[k] ? 1 : 0);
        os << buf;
      }
    }
  });
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["command"] = "locus";
  j["model"] = model_json(spec.base);
  j["over"] = locus_parameter_name(spec.over);
  j["from"] = spec.from;
  j["to"] = spec.to;
  j["steps"] = spec.steps;
  j["method"] = r.method;
  j["refinements"] = r.refinements;
  j["hungarian_assignments"] = r.hungarian_assignments;
  j["crossing_probes"] = r.crossing_probes;
  j["crossing_gap"] = r.crossing_gap;
  nlohmann::json cs = nlohmann::json::array();
  for (const auto& c : r.crossings) {
    cs.push_back({{"parameter", c.parameter},
                  {"eigenvalue", {c.eigenvalue.real(), c.eigenvalue.imag()}},
                  {"leaving", c.leaving}});
  }
  j["crossings"] = cs;
  files.add(path + ".json", [&](std::ostream& os) { os << j.dump(2) << '\n'; });
  files.commit();
}

}  // namespace oilc
