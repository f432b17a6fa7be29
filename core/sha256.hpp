#pragma once
#include <memory>
#include <string>
#include <string_view>

namespace preylab::core {
// Lower-case hex SHA-256 of the bytes (OpenSSL's EVP digest).
[[nodiscard]] std::string sha256_hex(std::string_view bytes);

// Incremental SHA-256, so that large canonical texts (a run's events) are hashed as they are
// produced instead of being built in memory first.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void update(std::string_view bytes);
  [[nodiscard]] std::string hex();  // finishes the digest

 private:
  struct State;
  std::unique_ptr<State> state_;
};
}  // namespace preylab::core
