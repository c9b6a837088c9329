#pragma once
// The message of the InputError a call throws, for tests of bad inputs.
#include <functional>
#include <string>

#include "semloc/util/error.h"

namespace semloc::test {

// The InputError's message, or "" when fn does not throw one.
inline std::string inputErrorMessage(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace semloc::test
