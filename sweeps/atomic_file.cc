#include "sweeps/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <stdexcept>

#include "model/errors.h"

namespace oilc {

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError("output", "cannot open '" + path + "' for writing");
    try {
      write(out);
      out.flush();
      if (!out) throw std::runtime_error("write to '" + path + "' failed");
    } catch (...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "'");
  }
}

}  // namespace oilc
