#include "kinema/base/number_format.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "kinema/base/error.h"

namespace kinema {
namespace {

// The shortest decimal form of `value` (1 to 17 significant digits) whose value `close`
// accepts, appended in its shortest form ("90", not "9e+01"); false when none is.
template <class Close>
bool append_shortest(std::string& out, double value, Close close) {
  char buffer[32];
  for (int precision = 1; precision <= 17; ++precision) {
    const auto result =
        std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, precision);
    double back = 0;
    std::from_chars(buffer, result.ptr, back);
    if (close(back)) {
      append_number(out, back);
      return true;
    }
  }
  return false;
}

// A unit in the last place of `value`.
double ulp(double value) {
  const double a = std::abs(value);
  return std::nextafter(a, HUGE_VAL) - a;
}

// The rounding Digits::computed allows (number_format.h says why).
constexpr int computed_ulps = 2;
constexpr double computed_angle_rad = 1e-12;

}  // namespace

void append_number(std::string& out, double value, Digits digits) {
  if (digits == Digits::computed && std::isfinite(value)) {
    const double tolerance = computed_ulps * ulp(value);
    append_shortest(out, value, [&](double back) { return std::abs(back - value) <= tolerance; });
    return;  // the 17-digit form reads back exactly, so one always fits
  }
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void append_degrees(std::string& out, double radians, Digits digits) {
  constexpr double deg_to_rad = std::numbers::pi / 180.0;
  // The inverse of the reader's step (·180 then /π overflowed to inf above about 1e306).
  const double degrees = radians / deg_to_rad;
  if (!std::isfinite(degrees))
    throw InputError("an angle of " + std::to_string(radians) +
                     " radians is too large to write in degrees (write radians instead)");
  const double tolerance =
      digits == Digits::computed ? std::max(computed_ulps * ulp(radians), computed_angle_rad) : 0.0;
  if (append_shortest(out, degrees, [&](double back) {
        return std::abs(back * deg_to_rad - radians) <= tolerance;
      }))
    return;
  append_number(out, degrees, digits);
}

}  // namespace kinema
