#pragma once
// Errors for invalid input, configuration and files. The message names the file, line or
// key, what was found and what was expected (SPEC section 8). Library code throws; drivers
// in tools/ catch, print one line and exit non-zero.

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace rpr {

// Bad input data or files (a dataset, a pair file, an image).
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// Bad configuration (unknown key, wrong type, out-of-range value).
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
};

// Concatenates its arguments with operator<< into one string.
template <typename... Args>
std::string str_cat(Args&&... args) {
  std::ostringstream out;
  (out << ... << std::forward<Args>(args));
  return out.str();
}

// "file:line" as used in every message about a text file.
inline std::string file_line(const std::string& file, long line) {
  return str_cat(file, ":", line);
}

}  // namespace rpr
