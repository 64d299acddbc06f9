// oilc merge: a sharded sweep back into the file of the unsharded run, trusting nothing a
// shard's files say until it is checked (see merge_shards in sweep.h).
#include <sys/stat.h>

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
#include "sweeps/sweep.h"

namespace oilc {
namespace {

[[noreturn]] void refuse(const std::string& file, const std::string& what) {
  throw InputError("shards", "'" + file + "': " + what);
}

// Fields of one sidecar, each checked for presence, type and range.
class Sidecar {
 public:
  explicit Sidecar(std::string file) : file_(std::move(file)) {}

  const nlohmann::json& object(const nlohmann::json& parent, const std::string& key,
                               const std::string& field) const {
    const nlohmann::json& v = member(parent, key, field);
    if (!v.is_object()) refuse(file_, "field '" + field + "' must be an object, got " + shown(v));
    return v;
  }

  long integer(const nlohmann::json& parent, const std::string& key, const std::string& field, long lo,
               long hi) const {
    const nlohmann::json& v = member(parent, key, field);
    const std::string range = " in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!v.is_number_integer())
      refuse(file_, "field '" + field + "' must be an integer" + range + ", got " + shown(v));
    // The parser stores every non-negative integer as unsigned: compare it as such first.
    const bool above = v.is_number_unsigned()
                           ? v.get<unsigned long long>() > static_cast<unsigned long long>(hi)
                           : v.get<long long>() > hi;
    if (above || v.get<long long>() < lo) {
      refuse(file_, "field '" + field + "' must be an integer" + range + ", got " + v.dump());
    }
    return static_cast<long>(v.get<long long>());
  }

  std::string checksum(const nlohmann::json& parent, const std::string& key, const std::string& field) const {
    const nlohmann::json& v = member(parent, key, field);
    const bool ok = v.is_string() && v.get<std::string>().size() == 16 &&
                    v.get<std::string>().find_first_not_of("0123456789abcdef") == std::string::npos;
    if (!ok) refuse(file_, "field '" + field + "' must be 16 lower-case hex digits, got " + shown(v));
    return v.get<std::string>();
  }

  double number(const nlohmann::json& parent, const std::string& key, const std::string& field) const {
    const nlohmann::json& v = member(parent, key, field);
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      refuse(file_, "field '" + field + "' must be a finite number, got " + shown(v));
    return v.get<double>();
  }

  bool boolean(const nlohmann::json& parent, const std::string& key, const std::string& field) const {
    const nlohmann::json& v = member(parent, key, field);
    if (!v.is_boolean()) refuse(file_, "field '" + field + "' must be true or false, got " + shown(v));
    return v.get<bool>();
  }

  std::string text(const nlohmann::json& parent, const std::string& key, const std::string& field) const {
    const nlohmann::json& v = member(parent, key, field);
    if (!v.is_string()) refuse(file_, "field '" + field + "' must be a string, got " + shown(v));
    return v.get<std::string>();
  }

  bool has(const nlohmann::json& parent, const std::string& key) const { return parent.contains(key); }

  const nlohmann::json& list(const nlohmann::json& parent, const std::string& key,
                             const std::string& field) const {
    const nlohmann::json& v = member(parent, key, field);
    if (!v.is_array()) refuse(file_, "field '" + field + "' must be a list, got " + shown(v));
    return v;
  }

  std::vector<std::string> strings(const nlohmann::json& parent, const std::string& key,
                                   const std::string& field) const {
    const nlohmann::json& v = member(parent, key, field);
    std::vector<std::string> out;
    if (v.is_array()) {
      for (const auto& x : v) {
        if (!x.is_string()) break;
        out.push_back(x.get<std::string>());
      }
    }
    if (out.empty() || out.size() != v.size()) {
      refuse(file_, "field '" + field + "' must be a non-empty list of names, got " + shown(v));
    }
    return out;
  }

 private:
  const nlohmann::json& member(const nlohmann::json& parent, const std::string& key,
                               const std::string& field) const {
    const auto it = parent.find(key);
    if (it == parent.end()) refuse(file_, "field '" + field + "' is missing");
    return *it;
  }
  static std::string shown(const nlohmann::json& v) {
    const std::string s = v.dump();
    return s.size() > 40 ? s.substr(0, 40) + "..." : s;
  }
  std::string file_;
};

struct Shard {
  std::string csv, sidecar_file;
  nlohmann::json meta;
  std::vector<std::string> columns;
  long configurations = 0, index = 0, count = 0, begin = 0, end = 0;
  long rows = 0, bytes = 0;
  std::string fnv1a64;
};

constexpr long kMaxShards = 1000000;                 // as --shard allows
constexpr long kMaxConfigurations = 4000000000000L;  // as a grid allows

Shard read_sidecar(const std::string& csv) {
  Shard s;
  s.csv = csv;
  s.sidecar_file = csv + ".json";
  require_regular_input(s.sidecar_file, "shards");  // a FIFO or a device would block
  std::ifstream f(s.sidecar_file);
  if (!f) throw InputError("shards", "missing sidecar '" + s.sidecar_file + "'");
  try {
    s.meta = nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    refuse(s.sidecar_file, std::string("malformed JSON: ") + e.what());
  }
  if (!s.meta.is_object()) refuse(s.sidecar_file, "must hold a JSON object");
  if (!s.meta.contains("shard"))
    refuse(s.sidecar_file, "is not a shard (no field 'shard'; written without --shard)");
  const Sidecar r(s.sidecar_file);
  s.columns = r.strings(s.meta, "columns", "columns");
  if (s.columns.front() != "config") refuse(s.sidecar_file, "field 'columns' must start with \"config\"");
  s.configurations = r.integer(s.meta, "configurations", "configurations", 0, kMaxConfigurations);
  const nlohmann::json& shard = r.object(s.meta, "shard", "shard");
  s.count = r.integer(shard, "count", "shard.count", 1, kMaxShards);
  s.index = r.integer(shard, "index", "shard.index", 0, s.count - 1);
  s.begin = r.integer(shard, "begin", "shard.begin", 0, s.configurations);
  s.end = r.integer(shard, "end", "shard.end", 0, s.configurations);
  const ShardRange expected =
      shard_range(s.configurations, static_cast<int>(s.index), static_cast<int>(s.count));
  if (s.begin != expected.begin || s.end != expected.end) {
    refuse(s.sidecar_file, "fields 'shard.begin', 'shard.end' must be " + std::to_string(expected.begin) +
                               ", " + std::to_string(expected.end) + " for shard " + std::to_string(s.index) +
                               "/" + std::to_string(s.count) + " of " + std::to_string(s.configurations) +
                               " configurations");
  }
  const nlohmann::json& content = r.object(s.meta, "csv", "csv");
  s.rows = r.integer(content, "rows", "csv.rows", 0, LONG_MAX);
  s.bytes = r.integer(content, "bytes", "csv.bytes", 0, LONG_MAX);
  s.fnv1a64 = r.checksum(content, "fnv1a64", "csv.fnv1a64");
  return s;
}

// The sweep the sidecars record, rebuilt to check every row against it: the grid from the swept
// axes' texts (which must give the values recorded beside them), the fixed part of the model,
// the columns.
struct SweepRows {
  SweepSpec spec;
  std::optional<Grid> grid;
  /// The sidecar's "planar" is the fixed model's needs_plane(): with a fixed sagittal gain and no
  /// turning it may only say that the fixed gains differed, not whether --planar was given.
  bool planar_known = true;
  long eig = -1, re = -1, im = -1, abs = -1, rho = -1, norm2 = -1, peak = -1, peak_power = -1, rms = -1,
       stochastic = -1, stationary = -1;
};

IterationModel fixed_model(const Sidecar& r, const std::string& file, const nlohmann::json& meta,
                           SweepSpec& spec, bool& planar_known) {
  const nlohmann::json& f = r.object(meta, "fixed", "fixed");
  IterationModel m;
  m.ds_share = r.number(f, "ds_share", "fixed.ds_share");
  spec.kf_ds_follows_kf = f.contains("kf_ds") && f["kf_ds"] == "= kf";
  if (!spec.kf_ds_follows_kf) m.kf_ds = r.number(f, "kf_ds", "fixed.kf_ds");
  spec.kl_sagittal_follows_kl = f.contains("kl_sagittal") && f["kl_sagittal"] == "= kl";
  if (!spec.kl_sagittal_follows_kl) m.kl_sagittal = r.number(f, "kl_sagittal", "fixed.kl_sagittal");
  m.turn_angle = r.number(f, "turn_angle_deg", "fixed.turn_angle_deg") * M_PI / 180.0;
  // A choice of the sidecar: one of its names, refused by the file otherwise.
  auto choice = [&](const std::string& field, const std::vector<std::string>& names) {
    const std::string v = r.text(f, field, "fixed." + field);
    if (!is_one_of(names, v))
      refuse(file, "field 'fixed." + field + "' must be " + choice_list(names, " or "));
    return v;
  };
  m.mode = parse_error_signal("fixed.mode", choice("mode", error_signal_names()));
  m.terminal = parse_terminal_anchor("fixed.terminal", choice("terminal", terminal_anchor_names()));
  m.planar = r.boolean(f, "planar", "fixed.planar");
  planar_known = !(m.planar && !spec.kl_sagittal_follows_kl && m.turn_angle == 0.0);
  if (!planar_known) m.planar = false;
  m.q_filter = static_cast<int>(r.integer(f, "q_filter", "fixed.q_filter", 0, 1000000));
  m.plant.mass_error = r.number(f, "mass_error", "fixed.mass_error");
  m.plant.height_error = r.number(f, "height_error", "fixed.height_error");
  m.plant.actuation_lag = r.number(f, "actuation_lag", "fixed.actuation_lag");
  m.plant.delay_samples = static_cast<int>(r.integer(f, "delay_samples", "fixed.delay_samples", 0, 1000000));
  m.plant.measurement = parse_measurement("fixed.measurement", choice("measurement", measurement_names()));
  m.plant.lowpass_cutoff = r.number(f, "lowpass_cutoff", "fixed.lowpass_cutoff");
  m.plant.sample_time = r.number(f, "sample_time", "fixed.sample_time");
  return m;
}

SweepRows sweep_rows(const Shard& shard) {
  const std::string& file = shard.sidecar_file;
  const nlohmann::json& meta = shard.meta;
  const Sidecar r(file);
  SweepRows out;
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
  spec.eigenvalues = std::find(shard.columns.begin(), shard.columns.end(), "eig") != shard.columns.end();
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
  if (out.grid->size() != shard.configurations) {
    refuse(file, "field 'configurations' is " + std::to_string(shard.configurations) + ", its grid has " +
                     std::to_string(out.grid->size()));
  }
  if (sweep_columns(spec) != shard.columns) {
    refuse(file, "field 'columns' are not the columns of the sweep it records");
  }
  const auto column = [&](const char* name) {
    const auto it = std::find(shard.columns.begin(), shard.columns.end(), name);
    return it == shard.columns.end() ? -1L : static_cast<long>(it - shard.columns.begin());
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

std::string print17(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// Rows per configuration of an eigenvalue sweep, by waypoint count: the matrix size, the same
// for every configuration with the same n.
using EigenvalueCounts = std::map<double, long>;

// Reads one shard CSV, checks it line by line and against its sidecar, and hands every line
// (without its newline) to `emit`; the header only when `with_header`.
template <class Emit>
void check_shard_csv(const Shard& s, const SweepRows& sweep, bool with_header, EigenvalueCounts& eigenvalues,
                     Emit&& emit) {
  require_regular_input(s.csv, "shards");
  std::ifstream in(s.csv, std::ios::binary);
  if (!in) refuse(s.csv, "cannot be read");
  const auto eig = std::find(s.columns.begin(), s.columns.end(), "eig");
  const long eig_col = eig == s.columns.end() ? -1 : static_cast<long>(eig - s.columns.begin());
  std::string header;
  for (size_t i = 0; i < s.columns.size(); ++i) header += (i ? "," : "") + s.columns[i];
  Fnv1a64 checksum;
  std::string line;
  std::vector<double> v(s.columns.size());
  std::vector<std::string> fields(s.columns.size());
  ConfigurationRows expected;  // of the configuration of the last row
  std::string repeated;        // the columns after the eigenvalue, the same in each of its rows
  double previous_modulus = 0.0, previous_arg = 0.0;
  long line_no = 0, rows = 0, last_config = s.begin - 1, last_eig = -1;
  const auto n_col = std::find(s.columns.begin(), s.columns.end(), "waypoints");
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
  while (std::getline(in, line)) {
    ++line_no;
    const bool newline = !in.eof();
    checksum.update(line);
    if (newline) checksum.update("\n");
    const std::string where = "line " + std::to_string(line_no);
    if (!newline) refuse(s.csv, where + " is incomplete (no newline at the end of the file)");
    if (line_no == 1) {
      if (line != header) refuse(s.csv, "the header is not the sidecar's columns " + header);
      if (with_header) emit(line);
      continue;
    }
    size_t pos = 0;
    for (size_t c = 0; c < s.columns.size(); ++c) {
      const size_t comma = line.find(',', pos);
      const bool last = c + 1 == s.columns.size();
      if ((comma == std::string::npos) != last) {
        refuse(s.csv, where + " does not have the header's " + std::to_string(s.columns.size()) + " fields");
      }
      const std::string field = line.substr(pos, last ? std::string::npos : comma - pos);
      char* stop = nullptr;
      errno = 0;
      v[c] = field.empty() ? NAN : std::strtod(field.c_str(), &stop);
      if (field.empty() || *stop != '\0' || errno == ERANGE || !std::isfinite(v[c])) {
        refuse(s.csv, where + ", column " + s.columns[c] + ": '" + field + "' is not a finite number");
      }
      fields[c] = field;
      pos = comma + 1;
    }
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
      if (n_col != s.columns.end()) last_n = v[static_cast<size_t>(n_col - s.columns.begin())];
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
    // The row against the sweep its sidecar records: each number written as the sweep writes it,
    // the parameters those of its configuration, the results in their ranges.
    for (size_t c = 0; c < s.columns.size(); ++c) {
      if (print17(v[c]) != fields[c]) {
        refuse(s.csv, where + ", column " + s.columns[c] + ": '" + fields[c] +
                          "' is not written as a sweep writes numbers (%.17g: '" + print17(v[c]) + "')");
      }
    }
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
        refuse(s.csv, where + ", column " + s.columns[static_cast<size_t>(column)] + ": " +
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
    ++rows;
    emit(line);
  }
  if (in.bad()) refuse(s.csv, "read error");
  if (line_no == 0) refuse(s.csv, "is empty (no header)");
  configuration_done("line " + std::to_string(line_no));
  if (last_config != s.end - 1) {
    refuse(s.csv, "holds configurations up to " + std::to_string(last_config) + ", the shard covers [" +
                      std::to_string(s.begin) + ", " + std::to_string(s.end) + ")");
  }
  if (rows != s.rows) {
    refuse(s.csv, "holds " + std::to_string(rows) + " rows, its sidecar records " + std::to_string(s.rows));
  }
  if (static_cast<long>(checksum.bytes()) != s.bytes || checksum.hex() != s.fnv1a64) {
    refuse(s.csv, "its bytes (" + std::to_string(checksum.bytes()) + ", FNV-1a 64 " + checksum.hex() +
                      ") are not the ones its sidecar records (" + std::to_string(s.bytes) + ", " +
                      s.fnv1a64 + ")");
  }
}

}  // namespace

namespace {

// Whether two paths name the same existing file (links followed, hard links included).
bool same_file(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

}  // namespace

void merge_shards(const std::vector<std::string>& shard_csvs, const std::string& output) {
  if (shard_csvs.empty()) throw InputError("shards", "no shard files given");
  if (output.empty()) throw InputError("--output", "the merge needs an output file");
  check_output_pair(output);
  // The merged pair must not replace a shard or a sidecar it reads (also through a link).
  for (const std::string& out : {output, output + ".json"}) {
    for (const std::string& csv : shard_csvs) {
      for (const std::string& in : {csv, csv + ".json"}) {
        if (same_file(out, in)) {
          throw InputError("--output", "'" + out + "' is the input '" + in +
                                           "': the merge would replace what it reads; choose another output");
        }
      }
    }
  }
  std::vector<Shard> shards;
  for (const auto& path : shard_csvs) shards.push_back(read_sidecar(path));
  const auto without_shard_fields = [](nlohmann::json m) {
    m.erase("shard");
    m.erase("csv");
    return m;
  };
  const Shard& first = shards.front();
  nlohmann::json common = without_shard_fields(first.meta);
  if (static_cast<long>(shards.size()) != first.count) {
    throw InputError("shards", "need all " + std::to_string(first.count) + " shards, got " +
                                   std::to_string(shards.size()));
  }
  std::vector<const Shard*> ordered(static_cast<size_t>(first.count), nullptr);
  for (const Shard& s : shards) {
    if (s.count != first.count || without_shard_fields(s.meta) != common) {
      refuse(s.sidecar_file, "belongs to a different sweep than '" + first.sidecar_file + "'");
    }
    if (ordered[static_cast<size_t>(s.index)]) {
      refuse(s.sidecar_file, "shard index " + std::to_string(s.index) + " also in '" +
                                 ordered[static_cast<size_t>(s.index)]->sidecar_file + "'");
    }
    ordered[static_cast<size_t>(s.index)] = &s;
  }
  const SweepRows sweep = sweep_rows(first);
  Fnv1a64 checksum;
  long rows = 0;
  EigenvalueCounts eigenvalues;
  AtomicFileSet files;  // the merged CSV and its sidecar replace the old pair together
  files.add(output, [&](std::ostream& os) {
    for (size_t i = 0; i < ordered.size(); ++i) {
      check_shard_csv(*ordered[i], sweep, i == 0, eigenvalues, [&](const std::string& line) {
        os << line << '\n';
        checksum.update(line);
        checksum.update("\n");
      });
      rows += ordered[i]->rows;
    }
  });
  common["csv"] = csv_content_json(rows, checksum);
  files.add(output + ".json", [&](std::ostream& os) { os << common.dump(2) << '\n'; });
  files.commit();
}

}  // namespace oilc
