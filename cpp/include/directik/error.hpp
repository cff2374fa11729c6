#pragma once
/// @file error.hpp
/// Project exceptions and the argument checks used at API entry points.

#include <stdexcept>
#include <string>

namespace directik {

/// Thrown for bad input (wrong size, non-finite values, invalid transforms, bad limits).
/// Messages name the expected and the actual value ("expected 6, got 5").
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Thrown where an operation needs data the robot does not have (e.g. dynamics
/// without link inertias).
class MissingData : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// Thrown by solve_batch / solve_path when their BatchControl asked them to stop (the stop flag
/// was set, or the poll callback returned false) before every target was solved. Every worker
/// thread has been joined when it is thrown.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
/// How format_number prints a number.
enum class NumberFormat {
  /// %g, six significant digits: "3.14159", "1e-12" (not std::to_string's "0.000000"), "nan",
  /// "inf". For limits and option values.
  Short,
  /// The shortest decimal that reads back as the same double (at most 17 significant digits):
  /// "3.2", "3.00000000001". For a value rejected against a bound it may miss by less than six
  /// digits show (a seed 1e-11 past its limit must not read "got 3" against "[-3, 3]").
  Exact,
};
/// A number as error messages print it (see NumberFormat).
std::string format_number(double v, NumberFormat format = NumberFormat::Short);
/// Throws InvalidArgument("<what>: expected <expected>, got <actual>") when they differ.
void check_size(const char* what, long expected, long actual);
/// Throws InvalidArgument when any of the n values at data is NaN or infinite.
void check_finite(const char* what, const double* data, long n);
}  // namespace detail

}  // namespace directik
