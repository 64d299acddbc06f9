#include "model/prelearn_config.h"

#include "model/errors.h"

namespace oilc {

PrelearnQuery prelearn_query(const ParameterSet& p, const PrelearnDatabase& db, const std::string& path,
                             const std::string& option) {
  PrelearnQuery q;
  for (size_t a = 0; a < db.axes.size(); ++a) {
    const std::string field = "'" + path + "': field 'axes[" + std::to_string(a) + "]': ";
    const PrelearnAxis& ax = db.axes[a];
    const ParameterSpec* spec = nullptr;
    for (const ParameterSpec& s : p.specs()) {
      if (s.key == ax.key) spec = &s;
    }
    if (spec == nullptr ||
        (spec->type != ParameterSpec::Type::kReal && spec->type != ParameterSpec::Type::kInteger)) {
      throw InputError(option, field + "'" + ax.key + "' is not a numeric configuration key of the walk");
    }
    if (spec->unit != ax.unit) {
      throw InputError(option, field + "unit '" + ax.unit + "' differs from the unit of " + ax.key + " ('" +
                                   spec->unit + "')");
    }
    q.theta.push_back(p.real(ax.key));
  }
  q.timing = {p.real("walk.t_ss"), p.real("walk.t_ds"), p.real("ilc.dt")};
  q.k = static_cast<int>(p.integer("ilc.prelearn_k"));
  q.distance = parse_prelearn_distance(p.text("ilc.prelearn_distance"), "ilc.prelearn_distance");
  q.resampling = parse_prelearn_resampling(p.text("ilc.prelearn_resampling"), "ilc.prelearn_resampling");
  return q;
}

PrelearnPrediction predict_from_file(const PrelearnDatabase& db, const PrelearnQuery& q,
                                     const std::string& path, const std::string& option) {
  try {
    return predict_delta_v(db, q);
  } catch (const InputError& e) {  // a database that cannot predict: name the key and the file
    throw InputError(option, "'" + path + "': field " + e.what());
  }
}

std::vector<Eigen::Vector2d> prelearned_offsets(const ParameterSet& p) {
  const std::string& path = p.text("ilc.prelearn");
  if (path.empty()) return {};
  const PrelearnDatabase db = read_prelearn_database(path, "ilc.prelearn");
  const PrelearnQuery q = prelearn_query(p, db, path, "ilc.prelearn");
  return predict_from_file(db, q, path, "ilc.prelearn").delta_v;
}

}  // namespace oilc
