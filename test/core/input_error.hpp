// The tests' check of a refusal: the call throws harmonic_nav::InputError and its message names
// every one of the given parts (the file, the key, the value...).
#pragma once

#include <gtest/gtest.h>

#include <exception>
#include <string>
#include <vector>

#include "harmonic_nav/core/error.hpp"

namespace harmonic_nav_test {

/// Expects `f` to throw InputError whose message contains every one of `parts`.
template <class F>
void expectInputError(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no InputError thrown (expected one mentioning '" << parts.front() << "')";
  } catch (const harmonic_nav::InputError& e) {
    const std::string what = e.what();
    for (const std::string& p : parts)
      EXPECT_NE(what.find(p), std::string::npos) << "message '" << what << "' lacks '" << p << "'";
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-InputError: " << e.what();
  }
}

}  // namespace harmonic_nav_test
