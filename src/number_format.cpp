#include "kinema/number_format.h"

#include <charconv>
#include <cmath>
#include <numbers>

#include "kinema/error.h"

namespace kinema {

void append_number(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void append_degrees(std::string& out, double radians) {
  constexpr double deg_to_rad = std::numbers::pi / 180.0;
  // The inverse of the reader's step (·180 then /π overflowed to inf above about 1e306).
  const double degrees = radians / deg_to_rad;
  if (!std::isfinite(degrees))
    throw InputError("an angle of " + std::to_string(radians) +
                     " radians is too large to write in degrees (write radians instead)");
  char buffer[32];
  for (int precision = 1; precision <= 17; ++precision) {
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, degrees,
                                      std::chars_format::general, precision);
    double back = 0;
    std::from_chars(buffer, result.ptr, back);
    if (back * deg_to_rad == radians) {
      append_number(out, back);  // shortest form of that value: "90", not "9e+01"
      return;
    }
  }
  append_number(out, degrees);
}

}  // namespace kinema
