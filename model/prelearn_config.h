#pragma once
// The configuration keys learning.prelearn* of `oilc simulate` on top of model/prelearn.h: theta* of
// the walk a ParameterSet describes, and Delta V(theta*) for (3.11) (docs/prelearning.md).
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "model/parameters.h"
#include "model/prelearn.h"

namespace oilc {

/// One walk of the sample set: configuration keys set on top of the build's conditions.
struct PrelearnSampleSpec {
  std::string label;
  std::vector<std::pair<std::string, std::string>> settings;
  /// Where the sample was given, e.g. "'set.yaml': samples[3] ('label')", for errors found when
  /// its walk is checked (empty: the built-in set).
  std::string origin;
};

/// A sample set from YAML (`oilc prelearn build --samples`, docs/prelearning.md): a map with the one
/// key `samples`, a non-empty list of maps, each a unique non-empty `label` and configuration keys
/// (nested or dotted, as in a configuration file), each checked against its range; a label is
/// printable text (no control characters) given once per walk. InputError naming `option`, the
/// file, the sample and the key otherwise.
/// `text` is the file `path` (io/input_file.h: read_prelearn_samples reads it).
std::vector<PrelearnSampleSpec> parse_prelearn_samples(const std::string& text, const std::string& path,
                                                       const std::string& option);

/// The query for the walk of `p` (theta* on the database's axes, the walk's timing, the keys
/// learning.prelearn_k / _distance / _resampling). InputError naming `option` and the file when an axis
/// is not a numeric configuration key or its unit differs from the key's.
PrelearnQuery prelearn_query(const ParameterSet& p, const PrelearnDatabase& db, const std::string& path,
                             const std::string& option);

/// predict_delta_v with its InputErrors naming `option` and the file.
PrelearnPrediction predict_from_file(const PrelearnDatabase& db, const PrelearnQuery& q,
                                     const std::string& path, const std::string& option);

/// Delta V(theta*) in the frame G_0 from `db`, the database named by learning.prelearn (read by
/// io/input_file.h: load_simulation_config); errors name learning.prelearn and the file.
std::vector<Eigen::Vector2d> prelearned_offsets(const ParameterSet& p, const PrelearnDatabase& db);

}  // namespace oilc
