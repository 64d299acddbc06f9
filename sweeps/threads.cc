#include "sweeps/threads.h"

#include "model/errors.h"

namespace oilc {

std::unique_ptr<tbb::global_control> limit_threads(int threads) {
  require_int_in_range("--threads", threads, 0, kMaxThreads);
  if (threads == 0) return nullptr;
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               static_cast<size_t>(threads));
}

}  // namespace oilc
