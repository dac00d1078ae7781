// SHA-256 of a stream of values: the determinism witness (docs/architecture.md "Outputs of a launch": accel_sha256 is
// the SHA-256 of raw samples, IEEE doubles, little-endian, in tick order).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace quell {

class Sha256 {
 public:
  Sha256();
  Sha256(Sha256&&) noexcept;
  Sha256& operator=(Sha256&&) noexcept;
  ~Sha256();

  void update(std::span<const uint8_t> bytes);
  // The bytes of `text` as they are.
  void update(std::string_view text);
  // The 8 bytes of `value`'s IEEE-754 representation, little-endian.
  void update(double value);
  template <std::size_t N>
  void update(const double (&values)[N]) {
    for (double v : values) update(v);
  }
  // Lower-case hex of the digest; the object then starts a new digest.
  std::string hex();

 private:
  struct Context;
  std::unique_ptr<Context> context_;
};

}  // namespace quell
