#pragma once
// Link masses of the simulated robot (docs/humanoid.md): the model inaccuracies of the thesis's
// whole-body simulation, where link masses were moved between links at a constant total mass of
// 77.5 kg (Appendix A.1, Table A.1, for TORO). The controller keeps the URDF's masses; the
// simulated robot gets the table's. A redistribution moves the CoM and the inertia of the limbs
// away from where the controller thinks they are, while the total mass, and with it the force
// that the contacts must carry, stays the same.
#include <map>
#include <string>
#include <vector>

#include "humanoid/robot.h"

namespace oilc::humanoid {

/// One row of Table A.1: a TORO link and its masses before and after the modification [kg].
struct TableA1Row {
  const char* toro_link;
  double original;
  double modified;
  const char* atlas_link; /**< the Atlas link of the same role, or nullptr (no counterpart) */
  int group; /**< rows of one group move mass among themselves (the table's sums per group are 0) */
};

/// Table A.1 as printed, with the Atlas link each row maps to (by the joint in front of it).
const std::vector<TableA1Row>& table_a1();

/// The masses [kg] of the links that Table A.1 changes, on the robot given (Atlas's link names):
/// within each group, every link the table lightens loses the same fraction of its own mass as
/// the TORO link did (1 - modified / original), and the mass removed goes to the links the table
/// makes heavier, in the proportion of their gains in the table. Each group, and so the total,
/// keeps its mass. InputError naming `humanoid.mass_errors` if the robot lacks a mapped link.
std::map<std::string, double> table_a1_masses(const Robot& robot);

/// Reads a mass table file (YAML map link: mass [kg]) for the links it names.
/// InputError naming `humanoid.mass_table` for an unreadable or malformed file, a value that is
/// not a positive finite mass, or a repeated link.
std::map<std::string, double> read_mass_table(const std::string& path);

/// Sets the robot's link masses to original + scale (table - original), keeping every inertia's
/// radius of gyration (the inertia scales with the mass). InputError naming `key` if a link is
/// not on the robot, a mass would not stay positive, or the total mass changes by more than
/// 1e-9 of itself (a redistribution keeps it). Returns the mass moved, sum |change| / 2 [kg].
double apply_mass_table(Robot& robot, const std::map<std::string, double>& table, double scale,
                        const std::string& key);

}  // namespace oilc::humanoid
