// core/sha256 against the FIPS 180-2 test vectors (Appendix B of the standard).
#include "core/sha256.hpp"

#include <gtest/gtest.h>

#include <string>

namespace preylab::core {
namespace {

TEST(Sha256, Fips180Vectors) {
  // FIPS 180-2, B.1 ("abc"), B.2 (448-bit message), B.3 (one million 'a').
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1'000'000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, EmptyInputAndEmbeddedNulBytes) {
  // SHA-256 of the empty string (widely published, e.g. NIST CAVP SHA256ShortMsg Len = 0).
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  // A NUL byte is data, not a terminator.
  EXPECT_NE(sha256_hex(std::string("a\0b", 3)), sha256_hex("a"));
  EXPECT_EQ(sha256_hex(std::string("a\0b", 3)).size(), 64u);
}

}  // namespace
}  // namespace preylab::core
