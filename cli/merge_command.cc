#include "cli/commands.h"
#include "sweeps/sweep.h"

namespace oilc::cli {

Action add_merge(CLI::App& app) {
  auto output = std::make_shared<std::string>();
  auto inputs = std::make_shared<std::vector<std::string>>();
  app.add_option("--output", *output, "merged CSV")->required();
  app.add_option("shards", *inputs, "the shard CSV files (their sidecars beside them)")->required();
  return [output, inputs]() {
    merge_shards(*inputs, *output);
    return 0;
  };
}

}  // namespace oilc::cli
