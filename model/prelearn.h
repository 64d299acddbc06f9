#pragma once
// The pre-learned knowledge database of the thesis's Section 3.1.3 and its k-NN prediction
// (3.4)-(3.12), docs/prelearning.md. Pure math and the database's JSON text (io/input_file.h reads the
// file): no simulator here (the
// database is built in sweeps/prelearn_build.h, the prediction reaches the simulator through
// model/prelearn_config.h).
//
// A sample holds the compensative VRP trajectory Delta V = R_1^T (V_l,1 - V_d,1) (3.4)-(3.6)
// learned on a walk with parameter vector theta_i, its timing and gains. A prediction for a new
// walk theta* picks the k nearest samples (3.7), weights them (3.8), resamples each to the new
// list length (3.9) and sums (3.10); V_l = V_d,0 + R_0 Delta V(theta*) initialises the list (3.11).
#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace oilc {

/// The file format: `format` names it, `version` is the layout (docs/prelearning.md).
inline constexpr const char* kPrelearnFormat = "oilc-prelearn-database";
inline constexpr int kPrelearnVersion = 1;

/// One axis of the parameter vector theta: a configuration key of `oilc simulate` and its unit
/// as that key is typed (walking.turn_angle in deg).
struct PrelearnAxis {
  std::string key;
  std::string unit;
};

struct PrelearnSample {
  std::string label;
  std::vector<double> theta; /**< values on the database's axes, in the axes' units */
  double t_ss = 0.0;         /**< T_SS of the walk [s] */
  double t_ds = 0.0;         /**< T_DS of the walk [s] */
  double dt_ilc = 0.0;       /**< dt_ILC of the walk [s]; n = 2 (T_SS + T_DS) / dt_ILC */
  double kf_ss = 0.0, kf_ds = 0.0, kl_sagittal = 0.0, kl_lateral = 0.0; /**< gains learned with [-] */
  std::map<std::string, std::string> settings; /**< the keys this sample set on top of the conditions */
  std::vector<Eigen::Vector2d> delta_v;        /**< (3.4): n waypoints in the frame G_1, x sagittal [m] */
};

struct PrelearnDatabase {
  std::vector<PrelearnAxis> axes;
  std::vector<PrelearnSample> samples;
  int extract_iteration = 1; /**< Delta V taken at the start of this iteration (thesis: 1) */
  /// Every configuration key of the walks (plant, disturbances, measurement, ...) as text,
  /// before each sample's own settings.
  std::map<std::string, std::string> conditions;
};

/// (3.7): the matrix M of d = sqrt(dtheta^T M dtheta).
///  kStandardised: M = diag(Sigma)^-1 (every axis in its own standard deviations; the default:
///                 the correlations of a designed sample set are the design's, not the walks');
///  kMahalanobis: M = Sigma_s^-1, Sigma_s = (1 - s) Sigma + s diag(Sigma), s = kPrelearnShrinkage
///                (Sigma of Table A.2 is singular: T_SS and T_DS vary together);
///  kThesis: M = Sigma as printed in (3.7).
enum class PrelearnDistance { kStandardised, kMahalanobis, kThesis };
/// (3.9): how a sample's list is mapped onto the new walk's n* waypoints.
///  kPhase:  SS onto SS and DS onto DS, linear interpolation between the sample's waypoints;
///  kIndex:  entry floor(j n_i / n*) for j = 0 .. n*-1 (the index ratio, kept inside the list);
///  kThesis: (3.9) as printed, entry floor(j T_iter,i / T_iter*) of the 1-based list for
///           j = 1 .. n*, clamped into 1 .. n_i where it leaves the list.
enum class PrelearnResampling { kPhase, kIndex, kThesis };

inline constexpr double kPrelearnShrinkage = 0.1;

/// Timing of a walk the prediction is for.
struct PrelearnTiming {
  double t_ss = 0.0, t_ds = 0.0, dt_ilc = 0.0; /**< [s] */
};

struct PrelearnQuery {
  std::vector<double> theta; /**< theta* on the database's axes */
  PrelearnTiming timing;
  int k = 3; /**< neighbours; more than the samples means all of them */
  PrelearnDistance distance = PrelearnDistance::kStandardised;
  PrelearnResampling resampling = PrelearnResampling::kPhase;
  int exclude = -1; /**< a sample left out (leave-one-out validation); -1: none */
};

struct PrelearnNeighbour {
  int sample = 0;
  double distance = 0.0; /**< (3.7) [-] for the Mahalanobis forms */
  double weight = 0.0;   /**< (3.8) */
};

struct PrelearnPrediction {
  std::vector<PrelearnNeighbour> neighbours; /**< nearest first */
  std::vector<Eigen::Vector2d> delta_v;      /**< (3.10): n* waypoints in G_0 coordinates [m] */
};

/// The number of waypoints n = 2 (T_SS + T_DS) / dt_ILC (InputError naming `name` if not whole).
int prelearn_waypoints(const PrelearnTiming& timing, const std::string& name = "walking.dt_ilc");

/// (3.9): sample `s`'s list on the new walk's n* waypoints.
std::vector<Eigen::Vector2d> resample_delta_v(const PrelearnSample& s, const PrelearnTiming& target,
                                              PrelearnResampling mode);

/// (3.7)'s M over the samples (all but `exclude`). InputError naming the axis when an axis has
/// the same value in every sample (nothing to scale it by).
Eigen::MatrixXd prelearn_metric(const PrelearnDatabase& db, PrelearnDistance mode, int exclude = -1);

/// (3.7)-(3.10). Exact matches (d = 0) share the weight equally: the thesis's 1/d is undefined
/// there (docs/prelearning.md).
PrelearnPrediction predict_delta_v(const PrelearnDatabase& db, const PrelearnQuery& q);

/// The database as JSON text (deterministic: the same database gives the same bytes).
std::string prelearn_database_text(const PrelearnDatabase& db);
/// Parses and validates a database. Every error is an InputError naming `option` (the key or
/// flag that gave the path), the file and the offending field.
PrelearnDatabase parse_prelearn_database(const std::string& text, const std::string& path,
                                         const std::string& option);
/// (io/input_file.h: read_prelearn_database reads the file and parses it here.)

PrelearnDistance parse_prelearn_distance(const std::string& name, const std::string& key);
PrelearnResampling parse_prelearn_resampling(const std::string& name, const std::string& key);

}  // namespace oilc
