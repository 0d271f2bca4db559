// SHA-256: the known answers of FIPS 180-2 (appendix B: "abc", the 448-bit message, a million
// "a"), the empty message (its value as every implementation prints it), fields that cannot
// run into each other, and file digests against coreutils' sha256sum, an implementation
// independent of OpenSSL, on a file spanning several 1 MiB read blocks.
#include "trajsim/records/sha256.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "support/run_command.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

TEST(Sha256Test, KnownAnswersOfFips180) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256Test, IncrementalUpdatesEqualOneUpdate) {
  Sha256 h;
  h.update("ab");
  h.update("");
  h.update("c");
  EXPECT_EQ(h.hex(), sha256_hex("abc"));
}

TEST(Sha256Test, FieldsCannotRunIntoEachOther) {
  // ("ab", "c") and ("a", "bc") are one message "abc" by update(), two by field()
  Sha256 a, b;
  a.field("ab");
  a.field("c");
  b.field("a");
  b.field("bc");
  EXPECT_NE(a.hex(), b.hex());
}

TEST(Sha256Test, FileDigestsMatchCoreutils) {
  const fs::path p = fs::path(::testing::TempDir()) / ("trajsim_sha256_" + std::to_string(::getpid()) + ".bin");
  std::mt19937 gen(7);
  std::string data(3 * (1 << 20) + 17, '\0');  // three whole read blocks and a part
  for (char& c : data) c = static_cast<char>(gen() & 0xff);
  std::ofstream(p, std::ios::binary) << data;
  auto d = file_sha256(p.string());
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d->bytes, data.size());
  EXPECT_EQ(d->sha256, sha256_hex(data));
  const auto r = trajsim::testing::run_command("sha256sum " + p.string());
  if (r.status == 0) {
    EXPECT_EQ(r.out.substr(0, 64), d->sha256);
  } else {
    ADD_FAILURE() << "sha256sum (coreutils) did not run: " << r.err;
  }
  fs::remove(p);
  auto missing = file_sha256(p.string());
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find(p.string()), std::string::npos);
}

}  // namespace
}  // namespace trajsim::sim
