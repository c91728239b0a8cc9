// Shortest round-trip text for doubles (see number_format.h).
#include "io/number_format.h"

#include <charconv>
#include <stdexcept>

namespace motionlab {

std::string formatShortest(double value) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (error != std::errc()) throw std::runtime_error("cannot format number");
  return std::string(buffer, end);
}

}  // namespace motionlab
