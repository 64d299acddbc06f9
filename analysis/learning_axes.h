#pragma once
// The learning loops of a model, one per axis. Without turning the sagittal and the lateral
// loop do not interact (a diagonal learning gain, the same plant on each axis), so the spectrum
// of the plane is the union of the two one-axis spectra: each axis has its own spectral radius
// and its own worst plant, and the larger of the two sets a verdict. Turning (R_Delta) couples
// the axes, and then only the plane has an answer.
#include <string>
#include <vector>

#include "analysis/iteration_model.h"

namespace oilc {

struct LearningAxis {
  /// "sagittal", "lateral", or "both" when the two axes are the same loop (equal gains, or a
  /// one-axis model).
  std::string name;
  double kl = 0.0;      /**< the axis's learning gain */
  IterationModel model; /**< the axis as a one-axis model (planar off) */
};

/// The independent loops of `m`: one ("both") when the axes have equal gains, two (sagittal,
/// lateral) when their gains differ, none when turning couples them.
std::vector<LearningAxis> learning_axes(const IterationModel& m);

/// Whether the axes of `m` are one loop each (no turning, or a one-axis model).
bool axes_uncoupled(const IterationModel& m);

/// One axis's spectral radius.
struct AxisRadius {
  std::string axis;
  double kl = 0.0;
  double spectral_radius = 0.0;
};
/// The spectral radius of each independent loop of `m` (spectral_radius_of, the automatic
/// route); empty when turning couples the axes.
std::vector<AxisRadius> axis_radii(const IterationModel& m);

/// The axis of `m` named `axis` ("sagittal" or "lateral"): its one-axis model. A model whose
/// axes are alike has both; std::logic_error when turning couples the axes.
IterationModel axis_model(const IterationModel& m, const std::string& axis);

}  // namespace oilc
