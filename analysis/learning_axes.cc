#include "analysis/learning_axes.h"
#include "analysis/spectrum_routes.h"

#include <stdexcept>

namespace oilc {
namespace {

IterationModel one_axis(IterationModel m, double kl) {
  m.planar = false;
  m.kl_sagittal = m.kl_lateral = kl;
  return m;
}

}  // namespace

bool axes_uncoupled(const IterationModel& m) { return !m.needs_plane() || m.turn_angle == 0.0; }

std::vector<LearningAxis> learning_axes(const IterationModel& m) {
  if (!axes_uncoupled(m)) return {};
  if (m.kl_sagittal == m.kl_lateral) return {{"both", m.kl_lateral, one_axis(m, m.kl_lateral)}};
  return {{"sagittal", m.kl_sagittal, one_axis(m, m.kl_sagittal)},
          {"lateral", m.kl_lateral, one_axis(m, m.kl_lateral)}};
}

std::vector<AxisRadius> axis_radii(const IterationModel& m) {
  std::vector<AxisRadius> out;
  for (const LearningAxis& a : learning_axes(m)) out.push_back({a.name, a.kl, spectral_radius_of(a.model)});
  return out;
}

IterationModel axis_model(const IterationModel& m, const std::string& axis) {
  if (!axes_uncoupled(m)) throw std::logic_error("axis_model: turning couples the axes");
  if (axis == "sagittal") return one_axis(m, m.kl_sagittal);
  if (axis == "lateral") return one_axis(m, m.kl_lateral);
  throw std::logic_error("axis_model: no axis " + axis);
}

}  // namespace oilc
