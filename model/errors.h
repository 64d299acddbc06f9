#pragma once
#include <stdexcept>
#include <string>
#include <utility>

namespace oilc {

/// Bad user input: names the parameter and the range it must lie in. The command line turns
/// it into a message on stderr and exit status 2.
class InputError : public std::invalid_argument {
 public:
  InputError(std::string parameter, const std::string& message)
      : std::invalid_argument(parameter + ": " + message), parameter_(std::move(parameter)) {}
  const std::string& parameter() const { return parameter_; }
  /// The message without the parameter: what() is "parameter: reason".
  std::string reason() const { return std::string(what()).substr(parameter_.size() + 2); }

 private:
  std::string parameter_;
};

/// A problem too large for this machine (a dense matrix beyond the memory the toolkit may use):
/// neither bad input nor a numerical failure, and not caught as either. Names the parameter
/// that sets the size (the caller may rename it as the user typed it); `oilc` exits with
/// status 2, as the remedy is a smaller input or another route.
class ResourceLimitError : public std::runtime_error {
 public:
  ResourceLimitError(std::string parameter, const std::string& message)
      : std::runtime_error(parameter + ": " + message), parameter_(std::move(parameter)) {}
  const std::string& parameter() const { return parameter_; }
  /// The message without the parameter's name.
  std::string reason() const { return std::string(what()).substr(parameter_.size() + 2); }

 private:
  std::string parameter_;
};

/// A numerical route could not deliver a trustworthy result (e.g. a root finder that failed
/// its own validation). Never silently replaced by NaN.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Range checks shared by every entry point. Each throws InputError naming `name`.
void require_finite(const std::string& name, double value);
void require_positive(const std::string& name, double value, const std::string& unit = "");
void require_in_range(const std::string& name, double value, double lo, double hi,
                      const std::string& unit = "");
void require_int_in_range(const std::string& name, long value, long lo, long hi);

/// Before an input file is opened: InputError naming `option` when `path` exists and is not a
/// regular file (a directory, a FIFO, a device, a socket: reading would block or never end). A
/// missing file is left to the reader's own "cannot read" message.
void require_regular_input(const std::string& path, const std::string& option);

/// The whole number k >= 1 with numerator = k * denominator, to a relative 1e-6 (durations
/// typed in decimal are rarely exact in binary). InputError naming `name` with `what` and the
/// ratio otherwise. The one whole-multiple check of the toolkit.
long require_whole_multiple(const std::string& name, double numerator, double denominator,
                            const std::string& what);

}  // namespace oilc
