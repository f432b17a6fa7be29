#pragma once
#include <string>
#include <string_view>

namespace preylab::core {
// Lower-case hex SHA-256 of the bytes (OpenSSL's EVP digest).
[[nodiscard]] std::string sha256_hex(std::string_view bytes);
}  // namespace preylab::core
