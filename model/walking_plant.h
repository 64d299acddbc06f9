#pragma once
// The plant side of the closed loop of simulate() (docs/model.md): what the DCM controller
// measures of the robot, and the robot's answer to a commanded force over one control sample.
// The point mass (model/plant.h) is one plant; the multi-body humanoid (humanoid/) is another,
// run by the same loop with the same learner, controller and measurements.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "model/plant.h"
#include "model/step_plan.h"

namespace oilc {

/// The plants of `oilc simulate --plant` and `oilc validate --plant`.
enum class PlantKind { kPointMass, kHumanoid };
/// "point-mass", "humanoid".
const char* plant_name(PlantKind kind);
/// The plant named `text`; InputError naming `option` for other text.
PlantKind parse_plant(const std::string& option, const std::string& text);

/// Why a robot can no longer walk: the run ends at `time`.
struct Fall {
  double time = 0.0; /**< [s] */
  std::string cause; /**< e.g. "pelvis 0.41 m below its standing height" */
};

class WalkingPlant {
 public:
  virtual ~WalkingPlant() = default;
  /// The CoM and its velocity as the controller estimates them, at the current sample.
  virtual PointMassState estimate() const = 0;
  /// The true robot's CoM, about which the VRP of the true total force is taken [m].
  virtual Eigen::Vector3d true_com() const = 0;
  virtual double true_mass() const = 0; /**< [kg] */
  /// Realises the commanded total force F_c of (2.5) over the sample [t, t + dt) of the plan
  /// phase `phase`, advances to t + dt and returns the forces that acted over the sample.
  virtual ForceBreakdown advance(double t, double dt, const Eigen::Vector3d& commanded,
                                 const Phase& phase) = 0;
  /// A fall detected at the last advance, or none.
  virtual std::optional<Fall> fall() const { return std::nullopt; }
  /// A copy in the same state, for looking one sample ahead; null where the plant cannot be copied.
  virtual std::unique_ptr<WalkingPlant> clone() const { return nullptr; }
};

/// The point mass of model/plant.h as a WalkingPlant: the controller's estimate is the true CoM.
class PointMassWalkingPlant final : public WalkingPlant {
 public:
  explicit PointMassWalkingPlant(PointMassPlant plant) : plant_(std::move(plant)) {}
  PointMassState estimate() const override { return plant_.state(); }
  Eigen::Vector3d true_com() const override { return plant_.state().com; }
  double true_mass() const override { return plant_.true_mass(); }
  ForceBreakdown advance(double t, double dt, const Eigen::Vector3d& commanded, const Phase& phase) override {
    const ForceBreakdown f = plant_.forces(t, dt, commanded, phase);
    plant_.integrate(f.total, dt);
    return f;
  }
  std::unique_ptr<WalkingPlant> clone() const override {
    return std::make_unique<PointMassWalkingPlant>(*this);
  }
  PointMassPlant& plant() { return plant_; }

 private:
  PointMassPlant plant_;
};

}  // namespace oilc
