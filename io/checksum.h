#pragma once
// FNV-1a, 64 bit (offset basis 0xcbf29ce484222325, prime 0x100000001b3), over bytes: the
// checksum a sweep's sidecar records of its CSV, written as 16 lower-case hex digits.
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace oilc {

class Fnv1a64 {
 public:
  void update(std::string_view bytes) {
    for (unsigned char c : bytes) {
      hash_ ^= c;
      hash_ *= 0x100000001b3ULL;
    }
    size_ += bytes.size();
  }
  std::uint64_t value() const { return hash_; }
  std::uint64_t bytes() const { return size_; }
  std::string hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(hash_));
    return buf;
  }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
  std::uint64_t size_ = 0;
};

}  // namespace oilc
