#include "quell/digest.hpp"

#include <gtest/gtest.h>

namespace quell {
namespace {

TEST(Sha256, KnownVectors) {
  Sha256 sha;
  EXPECT_EQ(sha.hex(), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  const uint8_t abc[] = {'a', 'b', 'c'};
  sha.update(abc);
  EXPECT_EQ(sha.hex(), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  sha.update(std::string_view("abc"));
  EXPECT_EQ(sha.hex(), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256, DoublesAreHashedAsLittleEndianIeee) {
  Sha256 by_value;
  by_value.update(1.0);
  const uint8_t bytes[] = {0, 0, 0, 0, 0, 0, 0xf0, 0x3f};  // 1.0 = 0x3ff0000000000000
  Sha256 by_bytes;
  by_bytes.update(bytes);
  EXPECT_EQ(by_value.hex(), by_bytes.hex());
}

}  // namespace
}  // namespace quell
