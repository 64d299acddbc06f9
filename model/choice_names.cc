#include "model/choice_names.h"

#include <cstddef>

#include "model/errors.h"

namespace oilc {
namespace {

// The enum's values in the order of their names.
template <class E, size_t N>
E parse(const std::string& parameter, const std::string& text, const std::vector<std::string>& names,
        const E (&values)[N]) {
  return values[choice_index(parameter, text, names)];
}

constexpr ErrorSignal kSignals[] = {ErrorSignal::kMeasured, ErrorSignal::kCommanded};
constexpr TerminalAnchor kAnchors[] = {TerminalAnchor::kAnalysis, TerminalAnchor::kPrinted};
constexpr MeasurementKind kMeasurements[] = {MeasurementKind::kIdeal, MeasurementKind::kForceSensor,
                                             MeasurementKind::kDcmModel};

template <class E, size_t N>
const char* name(E value, const std::vector<std::string>& names, const E (&values)[N]) {
  for (size_t i = 0; i < N; ++i)
    if (value == values[i]) return names[i].c_str();
  return names.front().c_str();
}

}  // namespace

const std::vector<std::string>& error_signal_names() {
  static const std::vector<std::string> names = {"measured", "commanded"};
  return names;
}
const std::vector<std::string>& terminal_anchor_names() {
  static const std::vector<std::string> names = {"analysis", "printed"};
  return names;
}
const std::vector<std::string>& measurement_names() {
  static const std::vector<std::string> names = {"ideal", "force-sensor", "dcm-model"};
  return names;
}

const char* error_signal_name(ErrorSignal signal) { return name(signal, error_signal_names(), kSignals); }
const char* terminal_anchor_name(TerminalAnchor anchor) {
  return name(anchor, terminal_anchor_names(), kAnchors);
}
const char* measurement_name(MeasurementKind kind) { return name(kind, measurement_names(), kMeasurements); }

ErrorSignal parse_error_signal(const std::string& parameter, const std::string& text) {
  return parse(parameter, text, error_signal_names(), kSignals);
}
TerminalAnchor parse_terminal_anchor(const std::string& parameter, const std::string& text) {
  return parse(parameter, text, terminal_anchor_names(), kAnchors);
}
MeasurementKind parse_measurement(const std::string& parameter, const std::string& text) {
  return parse(parameter, text, measurement_names(), kMeasurements);
}

size_t choice_index(const std::string& parameter, const std::string& text,
                    const std::vector<std::string>& names) {
  for (size_t i = 0; i < names.size(); ++i)
    if (text == names[i]) return i;
  throw InputError(parameter, "must be one of " + choice_list(names) + ", got '" + text + "'");
}

bool is_one_of(const std::vector<std::string>& names, const std::string& text) {
  for (const std::string& n : names)
    if (n == text) return true;
  return false;
}

std::string choice_list(const std::vector<std::string>& names, const std::string& separator) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : separator) + n;
  return out;
}

}  // namespace oilc
