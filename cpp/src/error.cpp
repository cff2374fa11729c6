#include "directik/error.hpp"

#include <cmath>

namespace directik::detail {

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
                            std::to_string(data[i]) + " at index " + std::to_string(i));
    }
  }
}

}  // namespace directik::detail
