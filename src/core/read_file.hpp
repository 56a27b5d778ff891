// Private to src/core. readWholeFile reads a whole file into memory with C stdio, refusing
// directories and reporting errno, so that a bad path gives an InputError instead of std::bad_alloc
// or a libstdc++ ios failure.
#pragma once

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "harmonic_nav/core/error.hpp"

namespace harmonic_nav {
namespace detail {

/// Returns the bytes of `path`; `what` names the kind of file in error messages ("map YAML file").
inline std::string readWholeFile(const std::string& path, const std::string& what) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    throw InputError(path, "", "cannot open " + what + ": " + std::strerror(err));
  }
  if (S_ISDIR(st.st_mode))
    throw InputError(path, "", "cannot open " + what + ": it is a directory");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    const int err = errno;
    throw InputError(path, "", "cannot open " + what + ": " + std::strerror(err));
  }
  std::string bytes;
  if (S_ISREG(st.st_mode) && st.st_size > 0) bytes.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const std::size_t got = std::fread(buf, 1, sizeof(buf), f);
    bytes.append(buf, got);
    if (got < sizeof(buf)) break;
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) throw InputError(path, "", "read error on " + what + ": " + std::strerror(err));
  return bytes;
}

/// A value as error messages show it: at most 60 characters, non-printable bytes as \xNN.
inline std::string printable(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (out.size() >= 60) {
      out += "...";
      break;
    }
    const unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      out += c;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\x%02x", u);
      out += buf;
    }
  }
  return out;
}

}  // namespace detail
}  // namespace harmonic_nav
