#pragma once
// The --threads option of sweep, region and bench: 0 means all cores.
#include <tbb/global_control.h>

#include <memory>

namespace oilc {

constexpr int kMaxThreads = 1024;
/// --threads 0 (and the Python keyword threads=0): all cores, the default.
constexpr int kAllCores = 0;

/// Limits TBB to `threads` workers for the lifetime of the returned object (nothing for 0).
/// InputError naming --threads unless 0 <= threads <= kMaxThreads.
std::unique_ptr<tbb::global_control> limit_threads(int threads);

}  // namespace oilc
