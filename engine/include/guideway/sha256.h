// SHA-256 (FIPS 180-4), used for job hashes (provenance) and case ids. Small, dependency-free,
// checked against the standard test vectors in tests/unit/test_job.cpp.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace guideway {

class Sha256 {
 public:
  Sha256();
  void update(std::string_view data);
  std::array<std::uint8_t, 32> digest();  // finalises; call once
  std::string hex_digest();                // the same in lower-case hex (64 digits)

 private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buf_{};
  std::size_t buf_len_ = 0;
  std::uint64_t total_ = 0;
};

// Lower-case hex SHA-256 of `data` (64 digits).
std::string sha256_hex(std::string_view data);

}  // namespace guideway
