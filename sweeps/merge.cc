// oilc merge: a sharded sweep back into the file of the unsharded run, trusting nothing a
// shard's files say until it is checked (see merge_shards in sweep.h); a region map's shards go
// to merge_region_shards (sweeps/region_merge.cc).
#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "analysis/arnoldi.h"
#include "analysis/spectrum_routes.h"
#include "io/atomic_file.h"
#include "io/checksum.h"
#include "model/choice_names.h"
#include "model/errors.h"
#include "sweeps/grid.h"
#include "sweeps/region.h"
#include "sweeps/shard_files.h"
#include "sweeps/sweep.h"

namespace oilc {
namespace {

void refuse(const std::string& file, const std::string& what) { refuse_shard(file, what); }

using Sidecar = ShardSidecar;

// The sweep the sidecars record, rebuilt to check every row against it: the grid from the swept
// axes' texts (which must give the values recorded beside them), the fixed part of the model,
// the columns.
struct SweepRows {
  SweepSpec spec;
  std::optional<Grid> grid;
  /// The sidecar's "planar" is the fixed model's needs_plane(): with a fixed sagittal gain and no
  /// turning it may only say that the fixed gains differed, not whether --planar was given.
  bool planar_known = true;
  std::vector<std::string> columns;
  long eig = -1, re = -1, im = -1, abs = -1, rho = -1, norm2 = -1, peak = -1, peak_power = -1, rms = -1,
       stochastic = -1, stationary = -1;
};

// The sidecar's columns: names, the first "config".
std::vector<std::string> recorded_columns(const Shard& shard) {
  const std::vector<std::string> columns =
      Sidecar(shard.sidecar_file).strings(shard.meta, "columns", "columns");
  if (columns.front() != "config") refuse(shard.sidecar_file, "field 'columns' must start with \"config\"");
  return columns;
}

IterationModel fixed_model(const Sidecar& r, const std::string& file, const nlohmann::json& meta,
                           SweepSpec& spec, bool& planar_known) {
  const nlohmann::json& f = r.object(meta, "fixed", "fixed");
  IterationModel m = recorded_model(r, file, f, "fixed.");
  spec.kf_ds_follows_kf = f.contains("kf_ds") && f["kf_ds"] == "= kf";
  if (!spec.kf_ds_follows_kf) m.kf_ds = r.number(f, "kf_ds", "fixed.kf_ds");
  spec.kl_sagittal_follows_kl = f.contains("kl_sagittal") && f["kl_sagittal"] == "= kl";
  if (!spec.kl_sagittal_follows_kl) m.kl_sagittal = r.number(f, "kl_sagittal", "fixed.kl_sagittal");
  planar_known = !(m.planar && !spec.kl_sagittal_follows_kl && m.turn_angle == 0.0);
  if (!planar_known) m.planar = false;
  return m;
}

SweepRows sweep_rows(const Shard& shard) {
  const std::string& file = shard.sidecar_file;
  const nlohmann::json& meta = shard.meta;
  const Sidecar r(file);
  SweepRows out;
  out.columns = recorded_columns(shard);
  SweepSpec& spec = out.spec;
  spec.base = fixed_model(r, file, meta, spec, out.planar_known);
  spec.sweep_waypoint_duration = r.boolean(meta, "sweep_waypoint_duration", "sweep_waypoint_duration");
  const std::string method = r.text(meta, "method", "method");
  if (!is_one_of(spectrum_method_names(), method))
    refuse(file, "field 'method' must be " + choice_list(spectrum_method_names(), ", "));
  spec.method = parse_spectrum_method("method", method);
  spec.norms = r.boolean(meta, "norms", "norms");
  if (spec.norms) spec.max_power = static_cast<int>(r.integer(meta, "max_power", "max_power", 1, 1000000));
  if (r.has(meta, "noise_sigma")) spec.noise_sigma = r.number(meta, "noise_sigma", "noise_sigma");
  spec.eigenvalues = std::find(out.columns.begin(), out.columns.end(), "eig") != out.columns.end();
  const nlohmann::json& swept = r.object(meta, "swept", "swept");
  const std::string duration = spec.sweep_waypoint_duration ? "T" : "t_iter";
  const std::vector<std::pair<std::string, std::string*>> axes = {{"waypoints", &spec.waypoints},
                                                                  {duration, &spec.duration},
                                                                  {"kf", &spec.kf},
                                                                  {"kl", &spec.kl},
                                                                  {"b", &spec.b},
                                                                  {"kxi", &spec.kxi}};
  if (swept.size() != axes.size()) {
    refuse(file,
           "field 'swept' must hold the axes waypoints, " + duration + ", kf, kl, b, kxi and no others");
  }
  for (const auto& [name, text] : axes) {
    const std::string field = "swept." + name;
    const nlohmann::json& axis = r.object(swept, name, field);
    *text = r.text(axis, "text", field + ".text");
    const nlohmann::json& values = r.list(axis, "values", field + ".values");
    ParameterValues parsed;
    try {
      parsed = parse_values(name, *text, std::max<long>(1, static_cast<long>(values.size())));
    } catch (const InputError& e) {
      refuse(file, "field '" + field + ".text': " + e.what());
    }
    bool same = parsed.values.size() == values.size();
    for (size_t i = 0; same && i < values.size(); ++i) {
      same = values[i].is_number() && values[i].get<double>() == parsed.values[i];
    }
    if (!same) refuse(file, "field '" + field + ".values' are not the values of its text '" + *text + "'");
  }
  out.grid.emplace(sweep_grid(spec));
  if (out.grid->size() != shard.total) {
    refuse(file, "field 'configurations' is " + std::to_string(shard.total) + ", its grid has " +
                     std::to_string(out.grid->size()));
  }
  if (sweep_columns(spec) != out.columns) {
    refuse(file, "field 'columns' are not the columns of the sweep it records");
  }
  const auto column = [&](const char* name) {
    const auto it = std::find(out.columns.begin(), out.columns.end(), name);
    return it == out.columns.end() ? -1L : static_cast<long>(it - out.columns.begin());
  };
  out.eig = column("eig");
  out.re = column("re");
  out.im = column("im");
  out.abs = column("abs");
  out.rho = column("spectral_radius");
  out.norm2 = column("norm2");
  out.peak = column("transient_peak");
  out.peak_power = column("transient_peak_power");
  out.rms = column("rms_offset");
  out.stochastic = column("stochastic_rms");
  out.stationary = column("noise_stationary");
  return out;
}

// What the rows of one configuration must be.
struct ConfigurationRows {
  long index = -1;
  std::string prefix;
  /// Eigenvalue rows (-1: not known: the Arnoldi route returns the few largest); a second
  /// count where the sidecar cannot tell whether the model was planar.
  long eigenvalues = -1, eigenvalues_planar = -1;
};

ConfigurationRows configuration_rows(const SweepRows& rows, long index, const std::string& csv,
                                     const std::string& where) {
  ConfigurationRows c;
  c.index = index;
  IterationModel m;
  // Every route returns all eigenvalues but Arnoldi (the few largest), which a failed mismatch
  // polynomial also falls back to at kArnoldiMinDimension and above.
  const auto count = [&](const IterationModel& x) -> long {
    const SpectrumRoute route = spectrum_route(x, rows.spec.method);
    const long dim = iteration_matrix_dimension(x);
    if (route == SpectrumRoute::kArnoldi) return -1;
    if (route == SpectrumRoute::kMismatch && rows.spec.method != SpectrumMethod::kPolynomial &&
        dim >= kArnoldiMinDimension)
      return -1;
    return dim;
  };
  try {
    m = sweep_configuration(rows.spec, rows.grid->at(index));
    validate(m);
    if (rows.eig >= 0) {
      c.eigenvalues = count(m);
      if (!rows.planar_known && !m.needs_plane()) {
        IterationModel planar = m;
        planar.planar = true;
        c.eigenvalues_planar = count(planar);
        if (c.eigenvalues_planar < 0) c.eigenvalues = -1;
      }
    }
  } catch (const InputError& e) {
    refuse(csv, where + ": configuration " + std::to_string(index) +
                    " of the grid its sidecar records is not a model a sweep computes (" + e.what() + ")");
  }
  c.prefix = sweep_row_prefix(index, m);
  return c;
}

// Rows per configuration of an eigenvalue sweep, by waypoint count: the matrix size, the same
// for every configuration with the same n.
using EigenvalueCounts = std::map<double, long>;

// Checks one shard CSV line by line and against its sidecar and the sweep, and hands every data
// line (without its newline) to `emit`.
template <class Emit>
void check_shard_csv(const Shard& s, const SweepRows& sweep, EigenvalueCounts& eigenvalues, Emit&& emit) {
  const std::vector<std::string>& columns = sweep.columns;
  const auto eig = std::find(columns.begin(), columns.end(), "eig");
  const long eig_col = eig == columns.end() ? -1 : static_cast<long>(eig - columns.begin());
  std::string header;
  for (size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  std::vector<double> v(columns.size());
  std::vector<std::string> fields(columns.size());
  ConfigurationRows expected;  // of the configuration of the last row
  std::string repeated;        // the columns after the eigenvalue, the same in each of its rows
  double previous_modulus = 0.0, previous_arg = 0.0;
  long last_config = s.begin - 1, last_eig = -1;
  const auto n_col = std::find(columns.begin(), columns.end(), "waypoints");
  double last_n = 0.0;
  // The eigenvalue rows of the configuration that ended at `line`.
  const auto configuration_done = [&](const std::string& where) {
    if (eig_col < 0 || last_eig < 0) return;
    const auto [it, fresh] = eigenvalues.emplace(last_n, last_eig + 1);
    if (!fresh && it->second != last_eig + 1) {
      refuse(s.csv, where + ": configuration " + std::to_string(last_config) + " has " +
                        std::to_string(last_eig + 1) + " eigenvalue rows, others with the same waypoints " +
                        std::to_string(it->second));
    }
    const long k = last_eig + 1;
    if (expected.eigenvalues >= 0 && k != expected.eigenvalues && k != expected.eigenvalues_planar) {
      refuse(s.csv, where + ": configuration " + std::to_string(last_config) + " has " + std::to_string(k) +
                        " eigenvalue rows, its iteration matrix has " + std::to_string(expected.eigenvalues) +
                        " eigenvalues");
    }
  };
  const auto row = [&](const std::string& line, const std::string& where) {
    parse_shard_row(s, columns, line, where, v, fields);
    const double config = v[0];
    const bool next_config = config == static_cast<double>(last_config + 1);
    bool in_order;
    if (eig_col < 0) {
      in_order = next_config;
    } else {
      const double e = v[static_cast<size_t>(eig_col)];
      in_order = (next_config && e == 0.0) ||
                 (config == static_cast<double>(last_config) && e == static_cast<double>(last_eig + 1));
      if (in_order && e == 0.0) configuration_done(where);
      if (in_order) last_eig = static_cast<long>(e);
      if (n_col != columns.end()) last_n = v[static_cast<size_t>(n_col - columns.begin())];
    }
    if (config < static_cast<double>(s.begin) || config >= static_cast<double>(s.end)) {
      refuse(s.csv, where + ": configuration " + line.substr(0, line.find(',')) +
                        " lies outside the shard's configurations [" + std::to_string(s.begin) + ", " +
                        std::to_string(s.end) + ")");
    }
    if (!in_order) {
      refuse(s.csv, where + ": configuration " + line.substr(0, line.find(',')) +
                        " is repeated or out of order (rows must follow the grid, each once)");
    }
    // The row against the sweep its sidecar records (each number is written as the sweep writes
    // it: parse_shard_row): the parameters those of its configuration, the results in their ranges.
    const long index = static_cast<long>(config);
    if (index != expected.index) expected = configuration_rows(sweep, index, s.csv, where);
    if (line.compare(0, expected.prefix.size(), expected.prefix) != 0 ||
        line[expected.prefix.size()] != ',') {
      refuse(s.csv, where + ": the parameters of configuration " + std::to_string(index) +
                        " are not those of its point of the grid the sidecar records (" + expected.prefix +
                        ")");
    }
    const auto at = [&](long column) { return v[static_cast<size_t>(column)]; };
    const auto nonnegative = [&](long column) {
      if (column >= 0 && !(at(column) >= 0.0)) {
        refuse(s.csv, where + ", column " + columns[static_cast<size_t>(column)] + ": " +
                          fields[static_cast<size_t>(column)] + " is negative");
      }
    };
    for (long column :
         {sweep.rho, sweep.abs, sweep.norm2, sweep.peak, sweep.peak_power, sweep.rms, sweep.stochastic})
      nonnegative(column);
    if (sweep.peak_power >= 0 && (at(sweep.peak_power) != std::floor(at(sweep.peak_power)) ||
                                  at(sweep.peak_power) > sweep.spec.max_power)) {
      refuse(s.csv, where + ", column transient_peak_power: must be a whole power in [0, " +
                        std::to_string(sweep.spec.max_power) + "]");
    }
    if (sweep.stationary >= 0) {
      const double st = at(sweep.stationary);
      if (st != 0.0 && st != 1.0) refuse(s.csv, where + ", column noise_stationary: must be 0 or 1");
      if (st == 0.0 && (at(sweep.rms) != 0.0 || at(sweep.stochastic) != 0.0)) {
        refuse(s.csv, where + ": noise_stationary 0 with a non-zero RMS (no stationary statistics there)");
      }
    }
    if (sweep.eig >= 0) {
      const double modulus = at(sweep.abs), re = at(sweep.re), im = at(sweep.im);
      if (std::abs(modulus - std::abs(Complex(re, im))) >
          4.0 * std::numeric_limits<double>::epsilon() * modulus) {
        refuse(s.csv, where + ", column abs: " + fields[static_cast<size_t>(sweep.abs)] +
                          " is not |re + i im| = " + print17(std::abs(Complex(re, im))));
      }
      std::string tail;
      for (size_t c = static_cast<size_t>(sweep.abs) + 1; c < fields.size(); ++c) tail += "," + fields[c];
      if (at(sweep.eig) == 0.0) {
        repeated = tail;
      } else {
        const double before = previous_modulus;
        if (modulus > before || (modulus == before && std::arg(Complex(re, im)) < previous_arg)) {
          refuse(s.csv, where + ": the eigenvalues of configuration " + std::to_string(index) +
                            " are not in the sweep's order (decreasing modulus)");
        }
        if (tail != repeated) {
          refuse(s.csv,
                 where + ": the columns after the eigenvalue differ from the configuration's first row");
        }
      }
      previous_modulus = modulus;
      previous_arg = std::arg(Complex(re, im));
    }
    last_config = static_cast<long>(config);
    emit(line);
  };
  read_shard_csv(s, header, row, [&](long lines) {
    configuration_done("line " + std::to_string(lines));
    if (last_config != s.end - 1) {
      refuse(s.csv, "holds configurations up to " + std::to_string(last_config) + ", the shard covers [" +
                        std::to_string(s.begin) + ", " + std::to_string(s.end) + ")");
    }
  });
}

// The sweep of `ordered` (all its shards in index order, sidecars alike) into `output`.
void merge_sweep(const std::vector<const Shard*>& ordered, const std::string& output) {
  const Shard& first = *ordered.front();
  nlohmann::json common = without_shard_fields(first.meta, {});
  const SweepRows sweep = sweep_rows(first);
  Fnv1a64 checksum;
  long rows = 0;
  EigenvalueCounts eigenvalues;
  AtomicFileSet files;  // the merged CSV and its sidecar replace the old pair together
  files.add(output, [&](std::ostream& os) {
    const auto put = [&](const std::string& line) {
      os << line << '\n';
      checksum.update(line);
      checksum.update("\n");
    };
    std::string header;
    for (size_t i = 0; i < sweep.columns.size(); ++i) header += (i ? "," : "") + sweep.columns[i];
    put(header);
    for (const Shard* s : ordered) {
      check_shard_csv(*s, sweep, eigenvalues, put);
      rows += s->rows;
    }
  });
  common["csv"] = csv_content_json(rows, checksum);
  files.add(output + ".json", [&](std::ostream& os) { os << common.dump(2) << '\n'; });
  files.commit();
}

}  // namespace

void merge_shards(const std::vector<std::string>& shard_csvs, const std::string& output) {
  if (shard_csvs.empty()) throw InputError("shards", "no shard files given");
  check_merge_output(shard_csvs, output);
  std::vector<Shard> shards;
  for (const auto& path : shard_csvs) shards.push_back(read_shard_sidecar(path));
  if (shards.front().command == "region") {
    merge_region_shards(shards, output);
    return;
  }
  for (const Shard& s : shards) {
    if (s.command == "sweep") recorded_columns(s);  // each shard's, before they are compared
  }
  merge_sweep(shard_set(shards, {}), output);
}

}  // namespace oilc
