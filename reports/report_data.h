#pragma once
// `oilc report`: writes the data behind every figure of the report (CSV + JSON sidecars) and
// the claims table into one folder; reports/make_report.py draws the figures from these files
// alone and writes index.html.
#include <ostream>
#include <string>

#include "model/simulator.h"

namespace oilc {

/// Writes into `folder` (created if missing), all files together or none (io/atomic_file.h,
/// AtomicFolder): an interrupted report leaves the previous files. Progress on `log`. With
/// `humanoid`, also the humanoid section (reports/humanoid_report.h: several minutes).
void write_report_data(const std::string& folder, std::ostream& log, const Plant* humanoid = nullptr);

}  // namespace oilc
