#include "analysis/learning_rate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/errors.h"

namespace oilc {
namespace {

constexpr int kFirstDifference = 1;  // delta_0 starts from rest: a different initial condition
constexpr double kSettled = 1.1;     // the ratios used agree within this factor: settled
constexpr int kTailPoints = 5;       // the tail tested for a floor has at least this many d_i

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t k = v.size();
  return k % 2 ? v[k / 2] : 0.5 * (v[k / 2 - 1] + v[k / 2]);
}

// max / min of the ratios d_{i+1} / d_i for a <= i < b.
double ratio_spread(const std::vector<double>& d, int a, int b) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (int i = a; i < b; ++i) {
    const double r = d[static_cast<size_t>(i + 1)] / d[static_cast<size_t>(i)];
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  return hi / lo;
}

}  // namespace

AxisRate axis_rate(const std::vector<Eigen::VectorXd>& differences) {
  AxisRate a;
  std::vector<double> norms;
  for (const Eigen::VectorXd& d : differences) norms.push_back(d.norm());
  a.norms = norms;
  const int k = static_cast<int>(norms.size());
  if (k >= 2 && norms[0] > 0.0) a.upper_bound = norms[1] / norms[0];
  for (double d : norms) {
    if (!(d > 0.0) || !std::isfinite(d)) return a;  // an exact zero: nothing left to decay
  }
  if (k < kFirstDifference + 2) return a;
  // The last half of the d_i, at least kTailPoints of them.
  const int tail = std::min(k - kFirstDifference, std::max(kTailPoints, (k - kFirstDifference) / 2));
  // Not the first ratio's differences: the transient from iteration 0 is no floor.
  const int tail_start = std::max(k - tail, std::min(k - 2, kFirstDifference + 2));
  std::vector<double> parallel;  // |cos| of consecutive differences in the tail
  for (int i = tail_start; i + 1 < k; ++i) {
    const Eigen::VectorXd& u = differences[static_cast<size_t>(i)];
    const Eigen::VectorXd& v = differences[static_cast<size_t>(i + 1)];
    parallel.push_back(std::abs(u.dot(v)) /
                       (norms[static_cast<size_t>(i)] * norms[static_cast<size_t>(i + 1)]));
  }
  // A decay (or growth) also changes its size by about the same factor at every step; a floor
  // whose differences keep one shape (a non-repetitive event at the same waypoints, of varying size
  // and sign, as a humanoid's contact timing gives) changes it irregularly.
  if (median(parallel) < kParallel || ratio_spread(norms, tail_start, k - 1) > kDecaySpread)
    a.floor = *std::max_element(norms.begin() + tail_start, norms.end());
  // The decay until it first reaches the floor (a later excursion of the noise above it does not
  // count), then up to kRateRatios ratios ending there.
  int last = kFirstDifference - 1;
  while (last + 1 < k && norms[static_cast<size_t>(last + 1)] > kAboveFloor * a.floor) ++last;
  const int first = std::max(kFirstDifference, last - kRateRatios);
  if (last - first < 1) return a;
  a.first = first;
  a.last = last;
  a.rate =
      std::pow(norms[static_cast<size_t>(last)] / norms[static_cast<size_t>(first)], 1.0 / (last - first));
  a.settled = last - first >= 2 && ratio_spread(norms, first, last) <= kSettled;  // one ratio: unknown
  return a;
}

MeasuredRate measure_learning_rate(const SimulationResult& run) {
  const int n = run.waypoints_per_iteration;
  // The walking iterations completed (the closing step and the standing after it are no iteration).
  const int iterations =
      n > 0 ? std::min(static_cast<int>(run.waypoints.size()) / n, static_cast<int>(run.iterations.size()))
            : 0;
  if (iterations < 4) {
    throw InputError("--iterations",
                     "the learning rate needs at least 4 iterations of learned offsets, got " +
                         std::to_string(iterations));
  }
  std::vector<Eigen::VectorXd> sag, lat;
  for (int i = 0; i + 1 < iterations; ++i) {
    Eigen::VectorXd ds(n), dl(n);
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2d d = run.waypoints[static_cast<size_t>((i + 1) * n + j)].learned -
                                run.waypoints[static_cast<size_t>(i * n + j)].learned;
      ds[j] = d.x();
      dl[j] = d.y();
    }
    sag.push_back(ds);
    lat.push_back(dl);
  }
  MeasuredRate m;
  m.iterations = iterations;
  m.sagittal = axis_rate(sag);
  m.lateral = axis_rate(lat);
  for (const AxisRate* a : {&m.sagittal, &m.lateral}) {
    if (a->rate && (!m.rate || *a->rate > *m.rate)) m.rate = a->rate;
  }
  return m;
}

}  // namespace oilc
