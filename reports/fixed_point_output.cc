#include "reports/fixed_point_output.h"

#include <cmath>
#include <iomanip>

#include "io/model_json.h"
#include "model/choice_names.h"
#include "oilc_version.h"

namespace oilc {

namespace {
nlohmann::json offsets(const VrpOffsets& o) { return {{"v_m", o.measured}, {"v_c", o.commanded}}; }
}  // namespace

nlohmann::json fixed_point_json(const IterationModel& m, double force, double mass,
                                const FixedPointComparison& c) {
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["model"] = model_json(m);       // the key of every command's JSON (check, tune, locus, region)
  j["parameters"] = model_json(m);  // the same, the key these commands had first
  j["parameters"]["force_lateral"] = force;
  j["parameters"]["mass"] = mass;
  j["units"] = {{"v_m", "m"}, {"v_c", "m"}, {"force_lateral", "N"}, {"mass", "kg"}, {"d", "m"}};
  j["description"] = "converged lateral VRP minus desired VRP at the first waypoint instant";
  j["d"] = c.d;
  j["spectral_radius"] = c.spectral_radius;
  j["spectral_radius_uncertainty"] =
      std::isfinite(c.rho_uncertainty) ? nlohmann::json(c.rho_uncertainty) : nlohmann::json(nullptr);
  j["marginal"] = c.marginal;
  j["closed_form"] = c.closed_form ? offsets(*c.closed_form) : nlohmann::json(nullptr);
  j["lifted"] = c.marginal ? nlohmann::json(nullptr) : offsets(c.lifted);
  j["sparse"] = c.sparse ? offsets(*c.sparse) : nlohmann::json(nullptr);
  if (c.simulated) {
    j["simulated"] = offsets(c.simulated->first_waypoint);
    j["simulated"]["iterations"] = c.simulated->iterations;
    j["simulated"]["converged"] = c.simulated->converged;
    j["simulated"]["dt_s"] = c.simulation_dt;
  } else {
    j["simulated"] = nullptr;
  }
  if (!c.simulation_note.empty()) j["simulation_note"] = c.simulation_note;
  nlohmann::json diff;
  if (c.closed_form)
    diff["closed_form_minus_lifted"] =
        offsets({c.closed_form->measured - c.lifted.measured, c.closed_form->commanded - c.lifted.commanded});
  if (c.sparse)
    diff["sparse_minus_lifted"] =
        offsets({c.sparse->measured - c.lifted.measured, c.sparse->commanded - c.lifted.commanded});
  if (c.simulated)
    diff["simulated_minus_lifted"] = offsets({c.simulated->first_waypoint.measured - c.lifted.measured,
                                              c.simulated->first_waypoint.commanded - c.lifted.commanded});
  j["differences"] = diff;
  // With rho >= 1 the learning diverges: (I - A)^-1 c is an equilibrium it never reaches. A
  // marginal rho (1 within its uncertainty, as oilc eig calls it) has no offsets at all.
  j["converges"] = c.converges();
  if (c.marginal) {
    j["note"] =
        "rho = 1 within its uncertainty (marginal): the learning neither converges nor diverges; "
        "no offsets";
  } else if (!(c.spectral_radius < 1.0)) {
    j["note"] = "rho >= 1: the learning diverges; the offsets are an unstable equilibrium, not a limit";
  }
  return j;
}

void print_fixed_points(std::ostream& out, const IterationModel& m, double force,
                        const FixedPointComparison& c) {
  if (c.marginal) {
    out << "oilc fixed-point: rho = " << c.spectral_radius
        << " (marginal: 1 within its uncertainty): the learning does not converge, there are no converged "
           "VRP offsets\n";
    return;
  }
  if (!(c.spectral_radius < 1.0)) {
    out << "oilc fixed-point: rho = " << c.spectral_radius
        << " >= 1: the learning diverges, there are no converged VRP offsets\n";
    return;
  }
  out << "oilc fixed-point: standing, n = " << m.n << ", T_iter = " << m.t_iter << " s, k_f = " << m.kf_ss
      << ", k_l = " << m.kl_lateral << ", " << error_signal_name(m.mode) << " mode, lateral force " << force
      << " N (d = " << c.d * 1e3 << " mm), rho = " << c.spectral_radius << "\n";
  out << "  converged VRP offsets at the first waypoint [mm]:    v_m - v_d      v_c - v_d\n"
      << std::fixed << std::setprecision(6);
  auto row = [&](const char* name, const VrpOffsets& o) {
    out << "  " << std::left << std::setw(44) << name << std::right << std::setw(14) << 1e3 * o.measured
        << std::setw(15) << 1e3 * o.commanded << "\n";
  };
  if (c.closed_form) row("closed form (3.72)/(3.73)", *c.closed_form);
  row("lifted (I - A)^-1 c", c.lifted);
  if (c.sparse) row("sparse periodic steady state (UMFPACK)", *c.sparse);
  if (c.simulated) row("closed-loop simulation", c.simulated->first_waypoint);
  if (!c.simulation_note.empty()) out << "  " << c.simulation_note << "\n";
  out.unsetf(std::ios::fixed);
}

}  // namespace oilc
