// The humanoid plant (docs/humanoid.md): its solver, foot schedule, mass table and robot loading
// against their definitions, and the robot in DART standing, walking, falling and learning.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "humanoid/foot_schedule.h"
#include "humanoid/humanoid_config.h"
#include "humanoid/humanoid_plant.h"
#include "humanoid/humanoid_simulation.h"
#include "humanoid/mass_table.h"
#include "humanoid/nnls.h"
#include "model/dcm_controller.h"
#include "model/errors.h"
#include "tests/test_support.h"

namespace oilc::humanoid {
namespace {

using testing_support::ScratchDir;

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// Throws an InputError that names `key`.
template <class F>
void expect_input_error(F&& f, const std::string& key) {
  try {
    f();
    ADD_FAILURE() << "no InputError for " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.parameter(), key) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Non-negative least squares against its optimality conditions and against enumeration.

double objective(const Eigen::MatrixXd& h, const Eigen::VectorXd& c, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(h * x) - c.dot(x);
}

TEST(Nnls, SatisfiesTheKuhnTuckerConditionsAndBeatsEveryActiveSet) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> z;
  for (int trial = 0; trial < 200; ++trial) {
    const int m = 1 + trial % 8, rows = m + 3;
    Eigen::MatrixXd a(rows, m);
    Eigen::VectorXd b(rows);
    for (int i = 0; i < rows; ++i) {
      b[i] = z(rng);
      for (int j = 0; j < m; ++j) a(i, j) = z(rng);
    }
    const Eigen::MatrixXd h = a.transpose() * a;
    const Eigen::VectorXd c = a.transpose() * b;
    bool converged = false;
    const Eigen::VectorXd x = non_negative_least_squares(h, c, nullptr, &converged);
    ASSERT_TRUE(converged);
    const Eigen::VectorXd w = c - h * x;  // minus the gradient
    for (int j = 0; j < m; ++j) {
      EXPECT_GE(x[j], 0.0);
      if (x[j] > 0.0)
        EXPECT_NEAR(w[j], 0.0, 1e-9 * (1.0 + c.norm()));
      else
        EXPECT_LE(w[j], 1e-9 * (1.0 + c.norm()));
    }
    // The minimum over every choice of free variables (the others held at zero).
    double best = 0.0;
    for (int mask = 1; mask < (1 << m); ++mask) {
      std::vector<int> idx;
      for (int j = 0; j < m; ++j)
        if (mask & (1 << j)) idx.push_back(j);
      Eigen::MatrixXd hs(idx.size(), idx.size());
      Eigen::VectorXd cs(idx.size());
      for (size_t r = 0; r < idx.size(); ++r) {
        cs[r] = c[idx[r]];
        for (size_t q = 0; q < idx.size(); ++q) hs(r, q) = h(idx[r], idx[q]);
      }
      const Eigen::VectorXd s = hs.ldlt().solve(cs);
      if ((s.array() < 0.0).any()) continue;
      Eigen::VectorXd full = Eigen::VectorXd::Zero(m);
      for (size_t r = 0; r < idx.size(); ++r) full[idx[r]] = s[r];
      best = std::min(best, objective(h, c, full));
    }
    EXPECT_NEAR(objective(h, c, x), best, 1e-9 * (1.0 + std::abs(best)));
  }
}

// ---------------------------------------------------------------------------------------------
// The foot schedule of a step plan.

TEST(FootSchedule, EachSwingLeavesAndReachesItsFootholdAtRestAndPeaksAtTheStepHeight) {
  WalkParameters w;
  w.iterations = 2;
  const StepPlan plan(w);
  const double h = 0.05;
  const FootSchedule feet(plan, h);
  int swings = 0;
  for (const Phase& p : plan.phases()) {
    if (p.kind != PhaseKind::kSingleSupport) continue;
    const int stance = p.side > 0 ? 0 : 1, swing = 1 - stance;
    ++swings;
    // The stance foot stands on the plan's VRP of the phase (the sole's centre).
    const FootMotion st = feet.at(stance, p.t_start + 0.5 * p.duration);
    EXPECT_TRUE(st.contact);
    EXPECT_NEAR((st.position.head<2>() - p.v_start.head<2>()).norm(), 0.0, 1e-12);
    // The swing foot: in the air inside the phase, at rest and on the ground at its ends.
    const FootMotion mid = feet.at(swing, p.t_start + 0.5 * p.duration);
    EXPECT_FALSE(mid.contact);
    EXPECT_NEAR(mid.position.z(), h, 1e-12);
    const FootMotion lift = feet.at(swing, p.t_start + 1e-9),
                     land = feet.at(swing, p.t_start + p.duration - 1e-9);
    EXPECT_LT(lift.velocity.norm(), 1e-6);
    EXPECT_LT(land.velocity.norm(), 1e-6);
    EXPECT_NEAR(lift.position.z(), 0.0, 1e-9);
    EXPECT_NEAR(land.position.z(), 0.0, 1e-9);
    // Velocity and acceleration are the derivatives of the position (central differences).
    for (double u : {0.2, 0.5, 0.8}) {
      const double t = p.t_start + u * p.duration, e = 1e-5;
      const FootMotion a = feet.at(swing, t - e), m = feet.at(swing, t), b = feet.at(swing, t + e);
      EXPECT_LT((m.velocity - (b.position - a.position) / (2 * e)).norm(), 1e-6);
      EXPECT_LT((m.acceleration - (b.velocity - a.velocity) / (2 * e)).norm(), 1e-4);
    }
    // Touchdown: the next SS phase of the swing foot stands where this swing ended.
    EXPECT_TRUE(feet.at(swing, p.t_start + p.duration + 1e-6).contact);
  }
  EXPECT_EQ(swings, 2 * w.iterations + 1);
  // Both feet end beside each other, a foot separation apart about the final standing point.
  const Eigen::Vector3d l = feet.at(0, plan.end_time()).position, r = feet.at(1, plan.end_time()).position;
  EXPECT_NEAR((0.5 * (l + r) - plan.phases().back().v_start).head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR((l - r).norm(), w.foot_separation, 1e-12);
}

TEST(FootSchedule, OnATurningWalkEachFootLandsAtTheHeadingOfThePhaseItStandsIn) {
  WalkParameters w;
  w.iterations = 3;
  w.turn_angle = 0.3;  // [rad] per iteration
  const StepPlan plan(w);
  const FootSchedule feet(plan, 0.05);
  double last_heading = 0.0;
  int turned = 0;
  for (const Phase& p : plan.phases()) {
    if (p.kind != PhaseKind::kSingleSupport) continue;
    const int stance = p.side > 0 ? 0 : 1, swing = 1 - stance;
    // The stance foot points where the frame of its phase points (the foot set down for it).
    EXPECT_NEAR(feet.at(stance, p.t_start + 0.5 * p.duration).yaw, p.heading, 1e-12);
    turned += std::abs(p.heading - last_heading) > 1e-9;
    last_heading = p.heading;
    // The swing foot's yaw rate and acceleration are the derivatives of its yaw.
    for (double u : {0.2, 0.5, 0.8}) {
      const double t = p.t_start + u * p.duration, e = 1e-5;
      const FootMotion a = feet.at(swing, t - e), m = feet.at(swing, t), b = feet.at(swing, t + e);
      EXPECT_NEAR(m.yaw_rate, (b.yaw - a.yaw) / (2 * e), 1e-6);
      EXPECT_NEAR(m.yaw_acceleration, (b.yaw_rate - a.yaw_rate) / (2 * e), 1e-4);
    }
  }
  EXPECT_GE(turned, w.iterations);  // the headings change: the test sees the turn
}

// ---------------------------------------------------------------------------------------------
// The robot, its mass table and the refusals of bad robots.

// The robot of the humanoid keys' defaults (Atlas, its feet, box soles).
RobotDescription atlas() { return to_humanoid_settings(ParameterSet(humanoid_parameters())).robot; }

TEST(MassTable, TableA1MovesMassWithinEachGroupAtConstantTotalMass) {
  // The thesis's table keeps the total mass of TORO: its changes sum to zero within each group.
  std::map<int, double> change;
  double original = 0.0, modified = 0.0;
  for (const TableA1Row& row : table_a1()) {
    change[row.group] += row.modified - row.original;
    original += row.original;
    modified += row.modified;
  }
  for (const auto& [group, sum] : change) EXPECT_NEAR(sum, 0.0, 1e-12) << "group " << group;
  EXPECT_NEAR(original, modified, 1e-12);

  Robot robot = load_robot(atlas());
  const double total = robot.mass;
  const std::map<std::string, double> masses = table_a1_masses(robot);
  std::map<int, double> before, after;
  for (const TableA1Row& row : table_a1()) {
    if (!row.atlas_link) continue;
    const double m0 = robot.skeleton->getBodyNode(row.atlas_link)->getMass();
    const double m1 = masses.at(row.atlas_link);
    before[row.group] += m0;
    after[row.group] += m1;
    if (row.modified < row.original) {
      // A lightened link loses the same fraction of its mass as its TORO link.
      EXPECT_NEAR(m1 / m0, row.modified / row.original, 1e-12) << row.atlas_link;
    } else {
      EXPECT_GT(m1, m0) << row.atlas_link;
    }
  }
  for (const auto& [group, m] : before) EXPECT_NEAR(after[group], m, 1e-9) << "group " << group;
  const double moved = apply_mass_table(robot, masses, 1.0, "humanoid.mass_errors");
  EXPECT_NEAR(robot.skeleton->getMass(), total, 1e-9 * total);
  EXPECT_GT(moved, 1.0);  // kilograms: a real redistribution
}

TEST(MassTable, RefusesUnknownLinksRepeatedLinksAndAChangedTotal) {
  ScratchDir dir("mass_table");
  write(dir / "unknown.yaml", "pelvis: 18.0\nno_such_link: 1.0\n");
  write(dir / "total.yaml", "pelvis: 20.0\n");
  write(dir / "negative.yaml", "pelvis: -1\n");
  write(dir / "repeated.yaml", "pelvis: 18.0\npelvis: 17.0\n");
  Robot robot = load_robot(atlas());
  const std::string key = "humanoid.mass_table";
  expect_input_error([&] { apply_mass_table(robot, read_mass_table(dir / "unknown.yaml"), 1.0, key); }, key);
  expect_input_error([&] { apply_mass_table(robot, read_mass_table(dir / "total.yaml"), 1.0, key); }, key);
  expect_input_error([&] { read_mass_table(dir / "negative.yaml"); }, key);
  expect_input_error([&] { read_mass_table(dir / "repeated.yaml"); }, key);
  expect_input_error([&] { read_mass_table(dir / "missing.yaml"); }, key);
  // A donor that would lose more than its own mass.
  expect_input_error([&] { apply_mass_table(robot, table_a1_masses(robot), 2.0, "humanoid.mass_scale"); },
                     "humanoid.mass_scale");
}

TEST(MassTable, TheMassRemovedGoesToTheHeavierLinksInProportionToTheirGainsInTheTable) {
  Robot robot = load_robot(atlas());
  const std::map<std::string, double> masses = table_a1_masses(robot);
  std::map<int, double> removed, table_gain;
  for (const TableA1Row& row : table_a1()) {
    if (!row.atlas_link) continue;
    const double m0 = robot.skeleton->getBodyNode(row.atlas_link)->getMass();
    if (row.modified < row.original)
      removed[row.group] += m0 - masses.at(row.atlas_link);
    else
      table_gain[row.group] += row.modified - row.original;
  }
  double lost = 0.0;
  for (const TableA1Row& row : table_a1()) {
    if (!row.atlas_link || row.modified < row.original) continue;
    const double gain = masses.at(row.atlas_link) - robot.skeleton->getBodyNode(row.atlas_link)->getMass();
    EXPECT_NEAR(gain, removed[row.group] * (row.modified - row.original) / table_gain[row.group], 1e-12)
        << row.atlas_link;
  }
  for (const auto& [group, kg] : removed) lost += kg;
  // The mass moved is what the lighter links lose (= what the heavier ones gain), and a scaled
  // table moves that times the scale, link by link.
  Robot scaled = load_robot(atlas());
  EXPECT_NEAR(apply_mass_table(robot, masses, 1.0, "humanoid.mass_errors"), lost, 1e-9);
  EXPECT_NEAR(apply_mass_table(scaled, masses, 0.5, "humanoid.mass_scale"), 0.5 * lost, 1e-9);
  const Robot original = load_robot(atlas());
  for (const auto& [link, m] : masses) {
    const double m0 = original.skeleton->getBodyNode(link)->getMass();
    EXPECT_NEAR(scaled.skeleton->getBodyNode(link)->getMass(), m0 + 0.5 * (m - m0), 1e-12) << link;
  }
}

TEST(MassTable, ALinkKeepsItsDensityItsInertiaScalesWithItsMass) {
  Robot robot = load_robot(atlas());
  const Robot original = load_robot(atlas());
  const std::map<std::string, double> masses = table_a1_masses(robot);
  apply_mass_table(robot, masses, 1.0, "humanoid.mass_errors");
  for (const auto& [link, m] : masses) {
    const dart::dynamics::Inertia& before = original.skeleton->getBodyNode(link)->getInertia();
    const dart::dynamics::Inertia& after = robot.skeleton->getBodyNode(link)->getInertia();
    const double ratio = m / before.getMass();
    ASSERT_GT(std::abs(ratio - 1.0), 1e-3) << link;  // the table changes it
    EXPECT_NEAR((after.getMoment() - ratio * before.getMoment()).norm(), 0.0,
                1e-12 * before.getMoment().norm())
        << link;
    EXPECT_NEAR((after.getLocalCOM() - before.getLocalCOM()).norm(), 0.0, 1e-15) << link;
  }
}

TEST(MassTable, EachLegRowMapsToTheAtlasLinkBehindTheJointOfItsName) {
  // TORO's leg links are named by the joint in front of them (RLEG_HIP_R: behind the right hip's
  // roll joint); Atlas's joints by side, place and axis (r_leg_hpx). Read from the URDF.
  const std::map<std::string, std::string> joint = {{"HIP_R", "hpx"}, {"HIP_P", "hpy"},   {"HIP_Y", "hpz"},
                                                    {"KNEE", "kny"},  {"ANKLE_R", "akx"}, {"ANKLE_P", "aky"}};
  const Robot robot = load_robot(atlas());
  int legs = 0;
  for (const TableA1Row& row : table_a1()) {
    const std::string toro = row.toro_link;
    if (!row.atlas_link || toro.find("LEG_") != 1) continue;
    const std::string side = toro[0] == 'R' ? "r" : "l";
    EXPECT_EQ(row.group, toro[0] == 'R' ? 4 : 5) << toro;  // the right or the left leg's group
    const dart::dynamics::BodyNode* b = robot.skeleton->getBodyNode(row.atlas_link);
    ASSERT_NE(b, nullptr) << row.atlas_link;
    EXPECT_EQ(b->getParentJoint()->getName(), side + "_leg_" + joint.at(toro.substr(5))) << toro;
    ++legs;
  }
  EXPECT_EQ(legs, 9);  // 3 right, 6 left (Table A.1 changes no right ankle, no right hip pitch)
}

TEST(Robot, RefusesAMissingOrMalformedUrdfAndFeetItDoesNotHave) {
  ScratchDir dir("urdf");
  write(dir / "bad.urdf", "<robot name='x'><link name='a'>\n");
  RobotDescription d = atlas();
  d.urdf = dir / "missing.urdf";
  expect_input_error([&] { load_robot(d); }, "humanoid.urdf");
  d.urdf = dir.path();  // a directory
  expect_input_error([&] { load_robot(d); }, "humanoid.urdf");
  d.urdf = dir / "bad.urdf";
  expect_input_error([&] { load_robot(d); }, "humanoid.urdf");
  d = atlas();
  d.left_foot = "l_hoof";
  expect_input_error([&] { load_robot(d); }, "humanoid.left_foot");
  d = atlas();
  d.right_foot = "r_situational_awareness_camera_link";  // a link without collision geometry
  expect_input_error([&] { load_robot(d); }, "humanoid.right_foot");
}

TEST(Robot, TheSolesAreTheBottomFacesOfTheFeetAndOnlyTheyCollide) {
  const Robot r = load_robot(atlas());
  for (int s = 0; s < 2; ++s) {
    EXPECT_GT(r.sole[s].length, 0.2);  // Atlas's feet: about 0.26 m x 0.13 m
    EXPECT_GT(r.sole[s].width, 0.1);
    EXPECT_LT(r.sole[s].center.z(), -0.05);  // below the ankle
  }
  int colliding = 0;
  for (size_t i = 0; i < r.skeleton->getNumBodyNodes(); ++i)
    colliding += r.skeleton->getBodyNode(i)->getNumShapeNodesWith<dart::dynamics::CollisionAspect>() > 0;
  EXPECT_EQ(colliding, 2);
}

TEST(HumanoidConfig, RefusesThePointMassOnlyKeysByName) {
  for (const PointMassOnlyKey& k : point_mass_only_keys()) {
    ParameterSet p(humanoid_parameters());
    const ParameterSpec& spec = simulation_parameter(k.key);
    const std::string value = spec.type == ParameterSpec::Type::kInteger ? "2"
                              : k.key == std::string("robot.mass")       ? "80"
                                                                         : "0.01";
    p.set(k.key, value);
    expect_input_error([&] { to_humanoid_settings(p); }, k.key);
  }
  ParameterSet p(humanoid_parameters());
  p.set("humanoid.mass_scale", "0.5");  // without mass_errors = scaled
  expect_input_error([&] { to_humanoid_settings(p); }, "humanoid.mass_scale");
}

TEST(HumanoidConfig, EveryHumanoidKeyReachesItsOwnSetting) {
  // Each humanoid.* key set to another allowed value changes exactly one field of the settings.
  auto num = [](double v) {
    std::ostringstream os;
    os.precision(17);
    os << v;
    return os.str();
  };
  auto fields = [&](const HumanoidSettings& h) {
    return std::vector<std::string>{h.robot.urdf,          h.robot.left_foot,
                                    h.robot.right_foot,    std::to_string(static_cast<int>(h.robot.sole)),
                                    num(h.robot.friction), std::to_string(static_cast<int>(h.mass_errors)),
                                    h.mass_table,          num(h.mass_scale),
                                    num(h.step_height),    num(h.fall_drop),
                                    num(h.fall_tilt),      num(h.contact_cfm)};
  };
  int keys = 0;
  for (const ParameterSpec& spec : humanoid_parameters()) {
    if (spec.key.rfind("humanoid.", 0) != 0) continue;
    ++keys;
    std::string value;
    switch (spec.type) {
      case ParameterSpec::Type::kReal: {
        const double d = std::stod(spec.default_value);
        value = parameter_specs::default_text(d + 0.25 * (spec.max - d));
        break;
      }
      case ParameterSpec::Type::kChoice:
        value = spec.choices.back();
        break;
      default:
        value = "other_" + spec.key.substr(9);
        break;
    }
    ParameterSet base(humanoid_parameters()), changed(humanoid_parameters());
    if (spec.key == "humanoid.mass_scale") {
      base.set("humanoid.mass_errors", "scaled");
      changed.set("humanoid.mass_errors", "scaled");
    }
    changed.set(spec.key, value);
    const std::vector<std::string> a = fields(to_humanoid_settings(base)),
                                   b = fields(to_humanoid_settings(changed));
    int differ = 0;
    for (size_t i = 0; i < a.size(); ++i) differ += a[i] != b[i];
    EXPECT_EQ(differ, 1) << spec.key << " = " << value;
  }
  EXPECT_EQ(keys, 12);
}

}  // namespace
}  // namespace oilc::humanoid
