// Leave-one-out validation of a pre-learning database (validate_prelearn_database, `oilc prelearn
// validate`) against a leave-one-out worked out by hand: the standardised distances (3.7) with the
// population deviations of the other samples, the k nearest, weights 1/d (3.8), the weighted sum
// (3.10) and the RMS of the difference. A database holding a near-copy of every sample must score
// the difference to that copy, never zero: a sample is never predicted from itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "model/prelearn.h"
#include "sweeps/prelearn_build.h"

namespace oilc {
namespace {

constexpr double kTss = 0.8, kTds = 0.2, kDt = 0.05;  // n = 40 waypoints

// Four walks on two axes and, 0.002 (sagittal axis) and 0.01 deg away, a near-copy of each whose
// Delta V differs by a constant offset o_i: the copies are far nearer each other than any
// other pair, in every standardised unit.
PrelearnDatabase near_copy_database(std::vector<Eigen::Vector2d>* offsets) {
  PrelearnDatabase db;
  db.axes = {{"walking.step_length", "m"}, {"walking.turn_angle", "deg"}};
  const double theta[4][2] = {{-0.1, 0.0}, {0.15, 0.0}, {0.15, 10.0}, {0.0, -10.0}};
  offsets->clear();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d o(1e-3 * (i + 1), -5e-4 * (i % 2 == 0 ? 1 : 2));
    offsets->push_back(o);
    for (int copy = 0; copy < 2; ++copy) {
      PrelearnSample s;
      s.label = "walk " + std::to_string(i) + (copy ? " copy" : "");
      s.theta = {theta[i][0] + copy * 0.002, theta[i][1] + copy * 0.01};
      s.t_ss = kTss;
      s.t_ds = kTds;
      s.dt_ilc = kDt;
      for (int j = 0; j < 40; ++j) {
        const Eigen::Vector2d base(0.01 * std::sin(0.3 * j + i), 0.02 * std::cos(0.2 * j - i) + 0.003 * i);
        s.delta_v.push_back(base + (copy ? o : Eigen::Vector2d::Zero()));
      }
      db.samples.push_back(s);
    }
  }
  return db;
}

// The leave-one-out of sample i by hand (same timing: the resampling is the identity).
struct ByHand {
  double rms_error = 0.0;
  std::vector<int> neighbours;
  std::vector<double> distances, weights;
};

ByHand leave_one_out_by_hand(const PrelearnDatabase& db, int i, int k) {
  const size_t axes = db.axes.size();
  std::vector<int> others;
  for (int s = 0; s < static_cast<int>(db.samples.size()); ++s) {
    if (s != i) others.push_back(s);
  }
  std::vector<double> mean(axes, 0.0), var(axes, 0.0);
  for (int s : others)
    for (size_t a = 0; a < axes; ++a) mean[a] += db.samples[s].theta[a] / others.size();
  for (int s : others)
    for (size_t a = 0; a < axes; ++a) var[a] += std::pow(db.samples[s].theta[a] - mean[a], 2) / others.size();
  std::vector<std::pair<double, int>> d;
  for (int s : others) {
    double q = 0.0;
    for (size_t a = 0; a < axes; ++a)
      q += std::pow(db.samples[s].theta[a] - db.samples[i].theta[a], 2) / var[a];
    d.push_back({std::sqrt(q), s});
  }
  std::stable_sort(d.begin(), d.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  d.resize(static_cast<size_t>(k));
  ByHand out;
  double sum = 0.0;
  for (const auto& [dist, s] : d) sum += 1.0 / dist;
  const size_t n = db.samples[i].delta_v.size();
  double e2 = 0.0;
  for (size_t j = 0; j < n; ++j) {
    Eigen::Vector2d v = Eigen::Vector2d::Zero();
    for (const auto& [dist, s] : d) v += (1.0 / dist / sum) * db.samples[s].delta_v[j];
    e2 += (v - db.samples[i].delta_v[j]).squaredNorm();
  }
  out.rms_error = std::sqrt(e2 / n);
  for (const auto& [dist, s] : d) {
    out.neighbours.push_back(s);
    out.distances.push_back(dist);
    out.weights.push_back(1.0 / dist / sum);
  }
  return out;
}

TEST(PrelearnValidation, ANearCopyPredictsASampleWithItsOffsetNeverPerfectly) {
  std::vector<Eigen::Vector2d> offsets;
  const PrelearnDatabase db = near_copy_database(&offsets);
  const auto rows =
      validate_prelearn_database(db, 1, PrelearnDistance::kStandardised, PrelearnResampling::kPhase);
  ASSERT_EQ(rows.size(), 8u);
  for (int i = 0; i < 8; ++i) {
    // k = 1: the prediction is the copy's list, so the error is the copy's constant offset.
    const int copy = i % 2 == 0 ? i + 1 : i - 1;
    ASSERT_EQ(rows[i].neighbours.size(), 1u);
    EXPECT_EQ(rows[i].neighbours[0].sample, copy) << i;
    EXPECT_NEAR(rows[i].rms_error, offsets[static_cast<size_t>(i / 2)].norm(), 1e-15) << i;
    EXPECT_GT(rows[i].rms_error, 5e-4) << i;
  }
}

TEST(PrelearnValidation, LeaveOneOutAgreesWithTheByHandRoute) {
  std::vector<Eigen::Vector2d> offsets;
  PrelearnDatabase db = near_copy_database(&offsets);
  db.samples[3].theta = {0.12, 1.0};  // break the symmetry of the pairs
  for (int k : {2, 3, 5}) {
    const auto rows =
        validate_prelearn_database(db, k, PrelearnDistance::kStandardised, PrelearnResampling::kPhase);
    ASSERT_EQ(rows.size(), db.samples.size());
    for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
      const ByHand h = leave_one_out_by_hand(db, i, k);
      ASSERT_EQ(rows[i].neighbours.size(), static_cast<size_t>(k));
      for (int q = 0; q < k; ++q) {
        EXPECT_EQ(rows[i].neighbours[q].sample, h.neighbours[q]) << "k " << k << " sample " << i;
        EXPECT_NEAR(rows[i].neighbours[q].distance, h.distances[q], 1e-12 * h.distances[q]);
        EXPECT_NEAR(rows[i].neighbours[q].weight, h.weights[q], 1e-12);
      }
      EXPECT_NEAR(rows[i].rms_error, h.rms_error, 1e-12 * h.rms_error + 1e-17)
          << "k " << k << " sample " << i;
      EXPECT_GT(rows[i].rms_error, 1e-4);
    }
  }
}

// The standardised distance worked out by hand. Three samples on one axis at 0, 1 and 3: leaving
// out the sample at 3, the others have mean 0.5 and population variance 0.25, so the distance
// from 3 to 1 is 2 / 0.5 = 4 and to 0 is 3 / 0.5 = 6; the weights 1/4 and 1/6 normalise to 0.6
// and 0.4. Leaving out the sample at 0: mean 2, variance 1, distances 1 and 3, weights 0.75 and
// 0.25. With Delta V = 1, 2 and 4 mm (constant lists) the predictions are 0.6 * 2 + 0.4 * 1 =
// 1.6 mm for the sample at 3 (error 2.4 mm) and 0.75 * 2 + 0.25 * 4 = 2.5 mm for the one at 0
// (error 1.5 mm).
TEST(PrelearnValidation, TheStandardisedDistanceOfThreeSamplesWorkedOutByHand) {
  PrelearnDatabase db;
  db.axes = {{"walking.step_length", "m"}};
  const double theta[3] = {0.0, 1.0, 3.0}, value[3] = {1e-3, 2e-3, 4e-3};
  for (int i = 0; i < 3; ++i) {
    PrelearnSample s;
    s.label = "s" + std::to_string(i);
    s.theta = {theta[i]};
    s.t_ss = kTss;
    s.t_ds = kTds;
    s.dt_ilc = kDt;
    s.delta_v.assign(40, Eigen::Vector2d(value[i], 0.0));
    db.samples.push_back(s);
  }
  const auto rows =
      validate_prelearn_database(db, 2, PrelearnDistance::kStandardised, PrelearnResampling::kPhase);
  ASSERT_EQ(rows.size(), 3u);
  ASSERT_EQ(rows[2].neighbours.size(), 2u);
  EXPECT_EQ(rows[2].neighbours[0].sample, 1);
  EXPECT_NEAR(rows[2].neighbours[0].distance, 4.0, 1e-12);
  EXPECT_NEAR(rows[2].neighbours[1].distance, 6.0, 1e-12);
  EXPECT_NEAR(rows[2].neighbours[0].weight, 0.6, 1e-12);
  EXPECT_NEAR(rows[2].rms_error, 2.4e-3, 1e-15);
  EXPECT_EQ(rows[0].neighbours[0].sample, 1);
  EXPECT_NEAR(rows[0].neighbours[0].distance, 1.0, 1e-12);
  EXPECT_NEAR(rows[0].neighbours[1].distance, 3.0, 1e-12);
  EXPECT_NEAR(rows[0].neighbours[0].weight, 0.75, 1e-12);
  EXPECT_NEAR(rows[0].rms_error, 1.5e-3, 1e-15);
}

}  // namespace
}  // namespace oilc
