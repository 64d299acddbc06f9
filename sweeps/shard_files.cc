#include "sweeps/shard_files.h"

#include <sys/stat.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "io/atomic_file.h"
#include "io/checksum.h"
#include "model/choice_names.h"
#include "model/errors.h"
#include "sweeps/grid.h"

namespace oilc {
namespace {

std::string shown(const nlohmann::json& v) {
  const std::string s = v.dump();
  return s.size() > 40 ? s.substr(0, 40) + "..." : s;
}

constexpr long kMaxShards = 1000000;                 // as --shard allows
constexpr long kMaxConfigurations = 4000000000000L;  // as a grid allows

}  // namespace

void refuse_shard(const std::string& file, const std::string& what) {
  throw InputError("shards", "'" + file + "': " + what);
}

const nlohmann::json& ShardSidecar::member(const nlohmann::json& parent, const std::string& key,
                                           const std::string& field) const {
  const auto it = parent.find(key);
  if (it == parent.end()) refuse_shard(file_, "field '" + field + "' is missing");
  return *it;
}

const nlohmann::json& ShardSidecar::object(const nlohmann::json& parent, const std::string& key,
                                           const std::string& field) const {
  const nlohmann::json& v = member(parent, key, field);
  if (!v.is_object()) refuse_shard(file_, "field '" + field + "' must be an object, got " + shown(v));
  return v;
}

long ShardSidecar::integer(const nlohmann::json& parent, const std::string& key, const std::string& field,
                           long lo, long hi) const {
  const nlohmann::json& v = member(parent, key, field);
  const std::string range = " in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!v.is_number_integer())
    refuse_shard(file_, "field '" + field + "' must be an integer" + range + ", got " + shown(v));
  // The parser stores every non-negative integer as unsigned: compare it as such first.
  const bool above = v.is_number_unsigned()
                         ? v.get<unsigned long long>() > static_cast<unsigned long long>(hi)
                         : v.get<long long>() > hi;
  if (above || v.get<long long>() < lo) {
    refuse_shard(file_, "field '" + field + "' must be an integer" + range + ", got " + v.dump());
  }
  return static_cast<long>(v.get<long long>());
}

std::string ShardSidecar::checksum(const nlohmann::json& parent, const std::string& key,
                                   const std::string& field) const {
  const nlohmann::json& v = member(parent, key, field);
  const bool ok = v.is_string() && v.get<std::string>().size() == 16 &&
                  v.get<std::string>().find_first_not_of("0123456789abcdef") == std::string::npos;
  if (!ok) refuse_shard(file_, "field '" + field + "' must be 16 lower-case hex digits, got " + shown(v));
  return v.get<std::string>();
}

double ShardSidecar::number(const nlohmann::json& parent, const std::string& key,
                            const std::string& field) const {
  const nlohmann::json& v = member(parent, key, field);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    refuse_shard(file_, "field '" + field + "' must be a finite number, got " + shown(v));
  return v.get<double>();
}

bool ShardSidecar::boolean(const nlohmann::json& parent, const std::string& key,
                           const std::string& field) const {
  const nlohmann::json& v = member(parent, key, field);
  if (!v.is_boolean()) refuse_shard(file_, "field '" + field + "' must be true or false, got " + shown(v));
  return v.get<bool>();
}

std::string ShardSidecar::text(const nlohmann::json& parent, const std::string& key,
                               const std::string& field) const {
  const nlohmann::json& v = member(parent, key, field);
  if (!v.is_string()) refuse_shard(file_, "field '" + field + "' must be a string, got " + shown(v));
  return v.get<std::string>();
}

const nlohmann::json& ShardSidecar::list(const nlohmann::json& parent, const std::string& key,
                                         const std::string& field) const {
  const nlohmann::json& v = member(parent, key, field);
  if (!v.is_array()) refuse_shard(file_, "field '" + field + "' must be a list, got " + shown(v));
  return v;
}

std::vector<std::string> ShardSidecar::strings(const nlohmann::json& parent, const std::string& key,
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
    refuse_shard(file_, "field '" + field + "' must be a non-empty list of names, got " + shown(v));
  }
  return out;
}

std::string shard_size_field(const std::string& command) {
  return command == "region" ? "cells" : "configurations";
}

Shard read_shard_sidecar(const std::string& csv) {
  Shard s;
  s.csv = csv;
  s.sidecar_file = csv + ".json";
  require_regular_input(s.sidecar_file, "shards");  // a FIFO or a device would block
  std::ifstream f(s.sidecar_file);
  if (!f) throw InputError("shards", "missing sidecar '" + s.sidecar_file + "'");
  try {
    s.meta = nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    refuse_shard(s.sidecar_file, std::string("malformed JSON: ") + e.what());
  }
  if (!s.meta.is_object()) refuse_shard(s.sidecar_file, "must hold a JSON object");
  if (!s.meta.contains("shard"))
    refuse_shard(s.sidecar_file, "is not a shard (no field 'shard'; written without --shard)");
  const ShardSidecar r(s.sidecar_file);
  s.command = r.text(s.meta, "command", "command");
  if (s.command != "sweep" && s.command != "region")
    refuse_shard(s.sidecar_file, "field 'command' must be \"sweep\" or \"region\" (the commands that shard)");
  const std::string size = shard_size_field(s.command);
  s.total = r.integer(s.meta, size, size, 0, kMaxConfigurations);
  const nlohmann::json& shard = r.object(s.meta, "shard", "shard");
  s.count = r.integer(shard, "count", "shard.count", 1, kMaxShards);
  s.index = r.integer(shard, "index", "shard.index", 0, s.count - 1);
  s.begin = r.integer(shard, "begin", "shard.begin", 0, s.total);
  s.end = r.integer(shard, "end", "shard.end", 0, s.total);
  const ShardRange expected = shard_range(s.total, static_cast<int>(s.index), static_cast<int>(s.count));
  if (s.begin != expected.begin || s.end != expected.end) {
    refuse_shard(s.sidecar_file, "fields 'shard.begin', 'shard.end' must be " +
                                     std::to_string(expected.begin) + ", " + std::to_string(expected.end) +
                                     " for shard " + std::to_string(s.index) + "/" + std::to_string(s.count) +
                                     " of " + std::to_string(s.total) + " " + size);
  }
  const nlohmann::json& content = r.object(s.meta, "csv", "csv");
  s.rows = r.integer(content, "rows", "csv.rows", 0, LONG_MAX);
  s.bytes = r.integer(content, "bytes", "csv.bytes", 0, LONG_MAX);
  s.fnv1a64 = r.checksum(content, "fnv1a64", "csv.fnv1a64");
  // A field the merge does not know is refused, inside these two objects too.
  const auto known = [&](const nlohmann::json& object, const std::string& prefix,
                         std::initializer_list<const char*> fields) {
    for (const auto& item : object.items()) {
      bool ok = false;
      for (const char* f : fields) ok = ok || item.key() == f;
      if (!ok) refuse_shard(s.sidecar_file, "unknown field '" + prefix + item.key() + "'");
    }
  };
  known(shard, "shard.", {"index", "count", "begin", "end", "marginal_cells"});
  known(content, "csv.", {"rows", "bytes", "fnv1a64"});
  return s;
}

nlohmann::json without_shard_fields(nlohmann::json meta, const std::vector<std::string>& own_fields) {
  meta.erase("shard");
  meta.erase("csv");
  for (const std::string& f : own_fields) meta.erase(f);
  return meta;
}

std::vector<const Shard*> shard_set(const std::vector<Shard>& shards,
                                    const std::vector<std::string>& own_fields) {
  const Shard& first = shards.front();
  const nlohmann::json common = without_shard_fields(first.meta, own_fields);
  if (static_cast<long>(shards.size()) != first.count) {
    throw InputError("shards", "need all " + std::to_string(first.count) + " shards, got " +
                                   std::to_string(shards.size()));
  }
  std::vector<const Shard*> ordered(static_cast<size_t>(first.count), nullptr);
  for (const Shard& s : shards) {
    if (s.count != first.count || without_shard_fields(s.meta, own_fields) != common) {
      refuse_shard(s.sidecar_file,
                   "belongs to a different " + first.command + " than '" + first.sidecar_file + "'");
    }
    if (ordered[static_cast<size_t>(s.index)]) {
      refuse_shard(s.sidecar_file, "shard index " + std::to_string(s.index) + " also in '" +
                                       ordered[static_cast<size_t>(s.index)]->sidecar_file + "'");
    }
    ordered[static_cast<size_t>(s.index)] = &s;
  }
  return ordered;
}

void check_merge_output(const std::vector<std::string>& shard_csvs, const std::string& output) {
  if (output.empty()) throw InputError("--output", "the merge needs an output file");
  check_output_pair(output);
  // The merged pair must not replace a shard or a sidecar it reads (also through a link).
  std::vector<std::string> inputs;
  for (const std::string& csv : shard_csvs) {
    inputs.push_back(csv);
    inputs.push_back(csv + ".json");
  }
  refuse_output_over_input({output, output + ".json"}, inputs);
}

IterationModel recorded_model(const ShardSidecar& r, const std::string& file, const nlohmann::json& f,
                              const std::string& prefix) {
  IterationModel m;
  m.ds_share = r.number(f, "ds_share", prefix + "ds_share");
  m.turn_angle = r.number(f, "turn_angle_deg", prefix + "turn_angle_deg") * M_PI / 180.0;
  // A choice of the sidecar: one of its names, refused by the file otherwise.
  auto choice = [&](const std::string& field, const std::vector<std::string>& names) {
    const std::string v = r.text(f, field, prefix + field);
    if (!is_one_of(names, v))
      refuse_shard(file, "field '" + prefix + field + "' must be " + choice_list(names, " or "));
    return v;
  };
  m.mode = parse_error_signal(prefix + "mode", choice("mode", error_signal_names()));
  m.terminal = parse_terminal_anchor(prefix + "terminal", choice("terminal", terminal_anchor_names()));
  m.planar = r.boolean(f, "planar", prefix + "planar");
  m.q_filter = static_cast<int>(r.integer(f, "q_filter", prefix + "q_filter", 0, 1000000));
  m.plant.mass_error = r.number(f, "mass_error", prefix + "mass_error");
  m.plant.height_error = r.number(f, "height_error", prefix + "height_error");
  m.plant.actuation_lag = r.number(f, "actuation_lag", prefix + "actuation_lag");
  m.plant.delay_samples =
      static_cast<int>(r.integer(f, "delay_samples", prefix + "delay_samples", 0, 1000000));
  m.plant.measurement = parse_measurement(prefix + "measurement", choice("measurement", measurement_names()));
  m.plant.lowpass_cutoff = r.number(f, "lowpass_cutoff", prefix + "lowpass_cutoff");
  m.plant.sample_time = r.number(f, "sample_time", prefix + "sample_time");
  return m;
}

std::string print17(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

void parse_shard_row(const Shard& s, const std::vector<std::string>& columns, const std::string& line,
                     const std::string& where, std::vector<double>& v, std::vector<std::string>& fields) {
  v.resize(columns.size());
  fields.resize(columns.size());
  size_t pos = 0;
  for (size_t c = 0; c < columns.size(); ++c) {
    const size_t comma = line.find(',', pos);
    const bool last = c + 1 == columns.size();
    if ((comma == std::string::npos) != last) {
      refuse_shard(s.csv,
                   where + " does not have the header's " + std::to_string(columns.size()) + " fields");
    }
    const std::string field = line.substr(pos, last ? std::string::npos : comma - pos);
    char* stop = nullptr;
    errno = 0;
    v[c] = field.empty() ? NAN : std::strtod(field.c_str(), &stop);
    if (field.empty() || *stop != '\0' || errno == ERANGE || !std::isfinite(v[c])) {
      refuse_shard(s.csv, where + ", column " + columns[c] + ": '" + field + "' is not a finite number");
    }
    fields[c] = field;
    pos = comma + 1;
  }
  for (size_t c = 0; c < columns.size(); ++c) {
    if (print17(v[c]) != fields[c]) {
      refuse_shard(s.csv, where + ", column " + columns[c] + ": '" + fields[c] + "' is not written as the " +
                              s.command + " writes numbers (%.17g: '" + print17(v[c]) + "')");
    }
  }
}

void read_shard_csv(const Shard& s, const std::string& header,
                    const std::function<void(const std::string& line, const std::string& where)>& row,
                    const std::function<void(long lines)>& done) {
  require_regular_input(s.csv, "shards");
  std::ifstream in(s.csv, std::ios::binary);
  if (!in) refuse_shard(s.csv, "cannot be read");
  Fnv1a64 checksum;
  std::string line;
  long line_no = 0, rows = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const bool newline = !in.eof();
    checksum.update(line);
    if (newline) checksum.update("\n");
    const std::string where = "line " + std::to_string(line_no);
    if (!newline) refuse_shard(s.csv, where + " is incomplete (no newline at the end of the file)");
    if (line_no == 1) {
      if (line != header) refuse_shard(s.csv, "the header is not the " + s.command + "'s columns " + header);
      continue;
    }
    row(line, where);
    ++rows;
  }
  if (in.bad()) refuse_shard(s.csv, "read error");
  if (line_no == 0) refuse_shard(s.csv, "is empty (no header)");
  done(line_no);
  if (rows != s.rows) {
    refuse_shard(s.csv,
                 "holds " + std::to_string(rows) + " rows, its sidecar records " + std::to_string(s.rows));
  }
  if (static_cast<long>(checksum.bytes()) != s.bytes || checksum.hex() != s.fnv1a64) {
    refuse_shard(s.csv, "its bytes (" + std::to_string(checksum.bytes()) + ", FNV-1a 64 " + checksum.hex() +
                            ") are not the ones its sidecar records (" + std::to_string(s.bytes) + ", " +
                            s.fnv1a64 + ")");
  }
}

}  // namespace oilc
