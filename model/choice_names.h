#pragma once
// The words a user types for each choice of the model (command-line flags, gains files,
// configurations, sweep sidecars, the JSON outputs, the Python keywords), the default first:
// the one place each is spelled. Help texts and refusals list them from here.
#include <cstddef>
#include <string>
#include <vector>

#include "model/learner.h"
#include "model/plant.h"

namespace oilc {

const std::vector<std::string>& error_signal_names();    /**< measured | commanded: (3.2) or (3.13) */
const std::vector<std::string>& terminal_anchor_names(); /**< analysis | printed (docs/model.md) */
const std::vector<std::string>& measurement_names();     /**< ideal | force-sensor | dcm-model */

const char* error_signal_name(ErrorSignal signal);
const char* terminal_anchor_name(TerminalAnchor anchor);
const char* measurement_name(MeasurementKind kind);

/// The value named `text`; InputError naming `parameter` ("must be one of a | b, got 'x'") for
/// any other text.
ErrorSignal parse_error_signal(const std::string& parameter, const std::string& text);
TerminalAnchor parse_terminal_anchor(const std::string& parameter, const std::string& text);
MeasurementKind parse_measurement(const std::string& parameter, const std::string& text);

/// The index of `text` in `names`; InputError naming `parameter` ("must be one of a | b, got
/// 'x'") when it is not there.
size_t choice_index(const std::string& parameter, const std::string& text,
                    const std::vector<std::string>& names);

/// Whether `text` is one of `names`.
bool is_one_of(const std::vector<std::string>& names, const std::string& text);

/// The names joined by `separator` ("a | b | c").
std::string choice_list(const std::vector<std::string>& names, const std::string& separator = " | ");

}  // namespace oilc
