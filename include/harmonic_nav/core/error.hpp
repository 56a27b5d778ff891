// Errors of the core: exceptions that name the file, the place in it and the bad value.
#pragma once

#include <stdexcept>
#include <string>

namespace harmonic_nav {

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
