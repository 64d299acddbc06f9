#pragma once
#include <fstream>
#include <functional>
#include <string>

namespace oilc {

/// Writes a file so that it either appears complete or not at all: the content goes to a
/// temporary file beside the target, which is renamed over it only after `write` returned and
/// the stream flushed without error. On any exception the temporary file is removed and the
/// exception propagates; an existing target is left untouched.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace oilc
