#pragma once
// `oilc report`: writes the data behind every figure of the report (CSV + JSON sidecars) and
// the claims table into one folder; reports/make_report.py draws the figures from these files
// alone and writes index.html.
#include <ostream>
#include <string>

namespace oilc {

/// Writes into `folder` (created if missing), all files together or none (io/atomic_file.h,
/// AtomicFolder): an interrupted report leaves the previous files. Progress on `log`.
void write_report_data(const std::string& folder, std::ostream& log);

}  // namespace oilc
