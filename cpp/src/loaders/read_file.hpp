#pragma once
// Private to the loaders (not installed): reading a file named by the user, bounded.

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <sys/stat.h>

#include "directik/error.hpp"

namespace directik::detail {

/// Largest file a loader reads (64 MiB): far above any robot description, and a bound on what
/// one path argument can make the process allocate.
constexpr long long max_file_bytes = 64LL << 20;

/// The bytes of the regular file at path. `what` starts every message ("model file", "URDF").
/// @throws InvalidArgument when the file cannot be opened, is not a regular file (a device such
///         as /dev/zero, a FIFO or a directory would be read without end or not at all) or holds
///         more than max_file_bytes
inline std::string read_bounded_file(const std::string& path, const std::string& what) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    throw InvalidArgument(what + ": expected a readable file, got '" + path + "' (" + std::strerror(errno) + ")");
  }
  if (!S_ISREG(info.st_mode)) {
    throw InvalidArgument(what + ": expected a regular file, got '" + path + "' (" +
                          (S_ISDIR(info.st_mode) ? "a directory" : "a device, FIFO or socket") + ")");
  }
  if (info.st_size > max_file_bytes) {
    throw InvalidArgument(what + ": expected at most " + std::to_string(max_file_bytes) + " bytes, got " +
                          std::to_string(static_cast<long long>(info.st_size)) + " in '" + path + "'");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InvalidArgument(what + ": expected a readable file, got '" + path + "' (" + std::strerror(errno) + ")");
  }
  // Read at most one byte more than allowed: a file that grew since stat() is refused too.
  std::string text(static_cast<std::size_t>(info.st_size) + 1, '\0');
  in.read(&text[0], static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  while (in && static_cast<long long>(text.size()) <= max_file_bytes) {
    char chunk[65536];
    in.read(chunk, sizeof chunk);
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (static_cast<long long>(text.size()) > max_file_bytes) {
    throw InvalidArgument(what + ": expected at most " + std::to_string(max_file_bytes) + " bytes, got more in '" +
                          path + "'");
  }
  return text;
}

}  // namespace directik::detail
