#pragma once
// Parameter values of a sweep: a single value, a range FROM:TO:STEP (both ends included when
// the step lands on them), or a comma list. Values of a range are FROM + i STEP, computed from
// i (not accumulated), so that the same text always gives the same doubles.
#include <string>
#include <vector>

namespace oilc {

struct ParameterValues {
  std::string name; /**< e.g. "kl" */
  std::string text; /**< as given */
  std::vector<double> values;
};

/// InputError naming `name` for malformed text, a zero or wrongly signed step, non-finite
/// numbers, or more than `max_values` values.
ParameterValues parse_values(const std::string& name, const std::string& text, long max_values = 100000000);

/// The product grid of several parameters, first parameter slowest.
class Grid {
 public:
  explicit Grid(std::vector<ParameterValues> axes);
  long size() const { return size_; }
  /// Values of configuration `index` (0 <= index < size()), one per axis.
  std::vector<double> at(long index) const;
  const std::vector<ParameterValues>& axes() const { return axes_; }

 private:
  std::vector<ParameterValues> axes_;
  long size_ = 1;
};

/// Configurations [begin, end) of shard `index` of `count`, contiguous and covering [0, size).
struct ShardRange {
  long begin;
  long end;
};
ShardRange shard_range(long size, int index, int count);
/// Parses "I/N" (0 <= I < N); InputError naming --shard otherwise.
void parse_shard(const std::string& text, int& index, int& count);

}  // namespace oilc
