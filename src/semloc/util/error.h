#pragma once

#include <stdexcept>
#include <string>

namespace semloc {

// Raised for bad input (missing or corrupt files, invalid values). The message names the file
// (or entry) and the problem; the CLI prints it and exits with code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Raised for invalid options (an options struct whose Check() fails).
class OptionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Throws OptionError(message) unless condition holds.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw OptionError(message);
}

}  // namespace semloc
