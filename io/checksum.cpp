// CRC-32 of the model files' content (see checksum.h).
#include "io/checksum.h"

#include <array>
#include <charconv>
#include <cstdio>

namespace motionlab {

namespace {

constexpr std::string_view kPrefix = "checksum crc32 ";

std::array<std::uint32_t, 256> makeTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}

}  // namespace

std::uint32_t crc32(std::string_view data, std::uint32_t previous) {
  static const std::array<std::uint32_t, 256> table = makeTable();
  std::uint32_t c = previous ^ 0xFFFFFFFFu;
  for (const char byte : data) c = table[(c ^ static_cast<unsigned char>(byte)) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::string checksumLine(std::string_view text) {
  char hex[16];
  std::snprintf(hex, sizeof(hex), "%08x", static_cast<unsigned>(crc32(text)));
  return std::string(kPrefix) + hex;
}

std::uint32_t linesChecksum(const std::vector<std::string>& lines, size_t count) {
  std::uint32_t sum = 0;
  for (size_t i = 0; i < count && i < lines.size(); ++i) {
    sum = crc32(lines[i], sum);
    sum = crc32("\n", sum);
  }
  return sum;
}

bool parseChecksumLine(std::string_view line, std::uint32_t* value, bool* valid) {
  if (line.rfind("checksum", 0) != 0) return false;
  *valid = false;
  if (line.rfind(kPrefix, 0) != 0) return true;
  const std::string_view digits = line.substr(kPrefix.size());
  if (digits.size() != 8) return true;
  std::uint32_t parsed = 0;
  const auto [end, error] =
      std::from_chars(digits.data(), digits.data() + digits.size(), parsed, 16);
  if (error != std::errc() || end != digits.data() + digits.size()) return true;
  *value = parsed;
  *valid = true;
  return true;
}

}  // namespace motionlab
