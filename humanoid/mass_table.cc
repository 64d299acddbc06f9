#include "humanoid/mass_table.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "model/errors.h"
#include "model/parameters.h"
#include "model/yaml_document.h"

namespace oilc::humanoid {
namespace {

enum Group { kTorso = 0, kHead, kRightArm, kLeftArm, kRightLeg, kLeftLeg };

std::string kg(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v << " kg";
  return os.str();
}

}  // namespace

const std::vector<TableA1Row>& table_a1() {
  // Appendix A.1, Table A.1 (TORO, OpenHRP3): link, original and modified mass [kg]. The Atlas
  // link of each row carries the joint of the same name (hip roll -> the link after hpx, ...);
  // atlas_v3_no_head has no neck or head, whose moves cancel (+1 kg, -1 kg).
  static const std::vector<TableA1Row> rows = {
      {"WAIST", 19.6, 21.6, "pelvis", kTorso},           {"NECK_LINK", 0.2, 1.2, nullptr, kHead},
      {"HEAD_LINK", 1.5, 0.5, nullptr, kHead},           {"HIP_LINK", 5.6, 3.6, "ltorso", kTorso},
      {"RARM_SHOULDER1", 2.6, 1.6, "r_clav", kRightArm}, {"RARM_SHOULDER2", 1.1, 2.1, "r_scap", kRightArm},
      {"RARM_SHOULDER3", 2.4, 3.4, "r_uarm", kRightArm}, {"RARM_LOWERARM", 2.2, 1.2, "r_larm", kRightArm},
      {"LARM_SHOULDER1", 2.6, 1.6, "l_clav", kLeftArm},  {"LARM_SHOULDER2", 1.1, 2.1, "l_scap", kLeftArm},
      {"LARM_SHOULDER3", 2.4, 3.4, "l_uarm", kLeftArm},  {"LARM_LOWERARM", 2.2, 1.2, "l_larm", kLeftArm},
      {"RLEG_HIP_R", 3.2, 4.2, "r_lglut", kRightLeg},    {"RLEG_HIP_Y", 2.6, 0.6, "r_uglut", kRightLeg},
      {"RLEG_KNEE", 5.7, 6.7, "r_lleg", kRightLeg},      {"LLEG_HIP_R", 3.2, 0.2, "l_lglut", kLeftLeg},
      {"LLEG_HIP_P", 2.6, 8.6, "l_uleg", kLeftLeg},      {"LLEG_HIP_Y", 2.6, 0.6, "l_uglut", kLeftLeg},
      {"LLEG_KNEE", 5.7, 4.7, "l_lleg", kLeftLeg},       {"LLEG_ANKLE_R", 0.4, 1.4, "l_foot", kLeftLeg},
      {"LLEG_ANKLE_P", 1.4, 0.4, "l_talus", kLeftLeg},
  };
  return rows;
}

std::map<std::string, double> table_a1_masses(const Robot& robot) {
  std::map<std::string, double> out;
  std::map<int, double> removed, gains;  // per group: Atlas mass removed, TORO gains [kg]
  for (const TableA1Row& row : table_a1()) {
    if (!row.atlas_link) continue;
    const dart::dynamics::BodyNode* b = robot.skeleton->getBodyNode(row.atlas_link);
    if (!b) {
      throw InputError("humanoid.mass_errors",
                       std::string("the built-in Table A.1 maps to Atlas's links; this robot has no link '") +
                           row.atlas_link + "' (give humanoid.mass_table for another robot)");
    }
    if (row.modified < row.original) {
      const double m = b->getMass() * row.modified / row.original;
      removed[row.group] += b->getMass() - m;
      out[row.atlas_link] = m;
    } else {
      gains[row.group] += row.modified - row.original;
    }
  }
  for (const TableA1Row& row : table_a1()) {
    if (!row.atlas_link || row.modified < row.original) continue;
    const double m = robot.skeleton->getBodyNode(row.atlas_link)->getMass();
    out[row.atlas_link] = m + removed[row.group] * (row.modified - row.original) / gains[row.group];
  }
  return out;
}

std::map<std::string, double> read_mass_table(const std::string& path) {
  const std::string key = "humanoid.mass_table";
  // The humanoid reads its own files (the URDF through DART, this table): it may include model/
  // only, not io/ (tests/include_graph.py).
  require_regular_input(path, key);  // a directory, a FIFO or a device
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  if (file) text << file.rdbuf();
  if (!file || file.bad()) throw InputError(key, "cannot read '" + path + "'");
  const YAML::Node root = parse_yaml_document(text.str(), path, key);
  if (!root.IsMap() || root.size() == 0)
    throw InputError(key, "'" + path + "' must hold a map of link: mass [kg]");
  std::map<std::string, double> out;
  for (const auto& kv : root) {
    const std::string link = kv.first.as<std::string>();
    const int line = kv.first.Mark().line + 1;
    if (!kv.second.IsScalar()) {
      throw InputError(key, "'" + path + "' line " + std::to_string(line) + ": the mass of '" + link +
                                "' must be a number [kg]");
    }
    const double m = parse_real(key, kv.second.as<std::string>());
    if (!(m > 0.0)) {
      throw InputError(key, "'" + path + "' line " + std::to_string(line) + ": the mass of '" + link +
                                "' must be positive, got " + kv.second.as<std::string>());
    }
    if (!out.emplace(link, m).second) {
      throw InputError(
          key, "'" + path + "' line " + std::to_string(line) + ": link '" + link + "' is given twice");
    }
  }
  return out;
}

double apply_mass_table(Robot& robot, const std::map<std::string, double>& table, double scale,
                        const std::string& key) {
  const double before = robot.skeleton->getMass();
  double after = before, moved = 0.0;
  std::map<dart::dynamics::BodyNode*, double> target;
  for (const auto& [link, mass] : table) {
    dart::dynamics::BodyNode* b = robot.skeleton->getBodyNode(link);
    if (!b) throw InputError(key, "names link '" + link + "', which the robot does not have");
    const double m = b->getMass() + scale * (mass - b->getMass());
    if (!(m > 0.0) || !std::isfinite(m)) {
      throw InputError(key, "link '" + link + "' would get mass " + kg(m) + "; it must stay positive");
    }
    after += m - b->getMass();
    moved += 0.5 * std::abs(m - b->getMass());
    target[b] = m;
  }
  if (std::abs(after - before) > 1e-9 * before) {
    throw InputError(key, "changes the total mass from " + kg(before) + " to " + kg(after) +
                              "; a redistribution keeps it (Table A.1)");
  }
  for (const auto& [b, m] : target) {
    dart::dynamics::Inertia in = b->getInertia();
    const double ratio = m / in.getMass();
    in.setMoment(in.getMoment() * ratio);
    in.setMass(m);
    b->setInertia(in);
  }
  robot.mass = robot.skeleton->getMass();
  return moved;
}

}  // namespace oilc::humanoid
