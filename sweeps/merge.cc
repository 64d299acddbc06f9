// oilc merge: a sharded sweep back into the file of the unsharded run, trusting nothing a
// shard's files say until it is checked (see merge_shards in sweep.h).
#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/checksum.h"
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

// Rows per configuration of an eigenvalue sweep, by waypoint count: the matrix size, the same
// for every configuration with the same n.
using EigenvalueCounts = std::map<double, long>;

// Reads one shard CSV, checks it line by line and against its sidecar, and hands every line
// (without its newline) to `emit`; the header only when `with_header`.
template <class Emit>
void check_shard_csv(const Shard& s, bool with_header, EigenvalueCounts& eigenvalues, Emit&& emit) {
  std::ifstream in(s.csv, std::ios::binary);
  if (!in) refuse(s.csv, "cannot be read");
  const auto eig = std::find(s.columns.begin(), s.columns.end(), "eig");
  const long eig_col = eig == s.columns.end() ? -1 : static_cast<long>(eig - s.columns.begin());
  std::string header;
  for (size_t i = 0; i < s.columns.size(); ++i) header += (i ? "," : "") + s.columns[i];
  Fnv1a64 checksum;
  std::string line;
  std::vector<double> v(s.columns.size());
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

void merge_shards(const std::vector<std::string>& shard_csvs, const std::string& output) {
  if (shard_csvs.empty()) throw InputError("shards", "no shard files given");
  if (output.empty()) throw InputError("--output", "the merge needs an output file");
  check_output_pair(output);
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
  Fnv1a64 checksum;
  long rows = 0;
  EigenvalueCounts eigenvalues;
  AtomicFileSet files;  // the merged CSV and its sidecar replace the old pair together
  files.add(output, [&](std::ostream& os) {
    for (size_t i = 0; i < ordered.size(); ++i) {
      check_shard_csv(*ordered[i], i == 0, eigenvalues, [&](const std::string& line) {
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
