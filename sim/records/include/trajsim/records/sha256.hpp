// SHA-256 digests (FIPS 180-4, computed by OpenSSL's EVP interface) as 64 lowercase hex
// digits. They bind a run's summary.json to the run.h5 beside it (a truncated, replaced or
// foreign run.h5 no longer matches) and a sweep's runs to its plan (the scenario text, the
// grid and the robots' compiled models).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "trajsim/planners/result.hpp"

namespace trajsim::sim {

/// An incremental SHA-256: update() any number of times, then hex() once.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  /// Adds `data` to the message.
  void update(std::string_view data);
  /// Adds `field` so that no two sequences of fields give the same message: its length
  /// (8 bytes, little-endian), then its bytes.
  void field(std::string_view field);
  /// The digest of everything added, as 64 lowercase hex digits; the object is spent after.
  std::string hex();

 private:
  struct Context;
  std::unique_ptr<Context> ctx_;
};

/// sha256 of `data`, hex.
std::string sha256_hex(std::string_view data);

/// A file's size and SHA-256.
struct FileDigest {
  std::uintmax_t bytes = 0;
  std::string sha256;
};

/// The size and SHA-256 of the regular file at `path`, read in 1 MiB blocks. Errors name the
/// path and the reason.
Result<FileDigest> file_sha256(const std::string& path);

}  // namespace trajsim::sim
