#include "directik/error.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace directik::detail {

std::string format_number(double v, NumberFormat format) {
  char buf[32];
  if (format == NumberFormat::Exact && std::isfinite(v)) {
    // A double whose shortest exact form has at most 15 digits prints that form at %.15g (the
    // double lies far closer to it than half a 15th digit; %g drops trailing zeros); 17 digits
    // always read back as the same double.
    for (int digits = 15; digits <= 17; ++digits) {
      std::snprintf(buf, sizeof buf, "%.*g", digits, v);
      if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void check_size(const char* what, long expected, long actual) {
  if (expected != actual) {
    throw InvalidArgument(std::string(what) + ": expected " + std::to_string(expected) +
                          " entries, got " + std::to_string(actual));
  }
}

void check_finite(const char* what, const double* data, long n) {
  for (long i = 0; i < n; ++i) {
    if (!std::isfinite(data[i])) {
      throw InvalidArgument(std::string(what) + ": expected finite values, got " +
                            format_number(data[i]) + " at index " + std::to_string(i));
    }
  }
}

}  // namespace directik::detail
