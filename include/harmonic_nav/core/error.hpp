// Errors of the core: exceptions that name the file, the place in it and the bad value.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace harmonic_nav {

/// A number as error messages show it: all its digits by default (0.1 + 0.2 reads
/// 0.30000000000000004), so that the value named is the value that was refused.
inline std::string showNumber(double v, int precision = 17) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

/// Bad input data (a map, a scenario file, an image). what() reads
/// "FILE: WHERE: MESSAGE", where WHERE is "line N", "key 'name'" or similar.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string where, const std::string& message)
      : std::runtime_error(compose(file, where, message)),
        file_(std::move(file)),
        where_(std::move(where)),
        message_(message) {}

  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  static std::string compose(const std::string& file, const std::string& where,
                             const std::string& message) {
    std::string s = file.empty() ? std::string("<input>") : file;
    if (!where.empty()) s += ": " + where;
    return s + ": " + message;
  }
  std::string file_, where_, message_;
};

}  // namespace harmonic_nav
