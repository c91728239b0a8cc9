#pragma once
// Content checksums of the model files: a trailing "checksum crc32 XXXXXXXX" line over the
// lines before it, so that a damaged or edited file is named as such instead of being parsed
// into a wrong model. Lines are summed with '\n' terminators whatever the file used, so a
// CRLF conversion does not count as damage.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace motionlab {

// CRC-32 (IEEE 802.3, the zlib / PNG polynomial); `previous` continues an earlier sum.
std::uint32_t crc32(std::string_view data, std::uint32_t previous = 0);

// "checksum crc32 1a2b3c4d" for the given text (which should end in '\n').
std::string checksumLine(std::string_view text);

// The checksum of lines[0, count), each taken with a '\n' terminator.
std::uint32_t linesChecksum(const std::vector<std::string>& lines, size_t count);

// Whether `line` is a checksum line; if so its value goes to *value. A line that starts with
// "checksum" but is malformed returns true with *valid = false.
bool parseChecksumLine(std::string_view line, std::uint32_t* value, bool* valid);

}  // namespace motionlab
