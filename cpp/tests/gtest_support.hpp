// What the GoogleTest cases share: EXPECT_INVALID, and the library's enums
// printed by name in failure messages (GoogleTest would print their bytes).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace graspopt {
// Any enum of the library with a to_string (found by argument-dependent
// lookup); GoogleTest prints through operator<< when there is one.
template <class E, class = std::enable_if_t<std::is_enum_v<E>>, class = decltype(to_string(std::declval<E>()))>
std::ostream& operator<<(std::ostream& os, E value) {
  return os << to_string(value);
}
namespace lp {
using graspopt::operator<<;
}  // namespace lp
}  // namespace graspopt

namespace graspopt_test {
// A sweep's size in the default test run and in the long tier
// (`scripts/test.sh --long` sets GRASPOPT_LONG=1): the default run keeps a
// fixed sample (the first `sample` trials of the same seeded sequence), the
// long tier the full budget.
inline int budget(int sample, int full) {
  const char* v = std::getenv("GRASPOPT_LONG");
  return v != nullptr && std::strcmp(v, "1") == 0 ? full : sample;
}
}  // namespace graspopt_test

// The statement throws std::invalid_argument whose message names `needle`
// (the library's argument checks say which field is wrong; EXPECT_THROW
// cannot look at the message).
#define EXPECT_INVALID(stmt, needle)                                                                \
  do {                                                                                              \
    bool thrown_ = false;                                                                           \
    std::string what_;                                                                              \
    try {                                                                                           \
      stmt;                                                                                         \
    } catch (const std::invalid_argument& e) {                                                      \
      thrown_ = true;                                                                               \
      what_ = e.what();                                                                             \
    }                                                                                               \
    EXPECT_TRUE(thrown_) << #stmt " should throw std::invalid_argument naming '" << (needle) << "'"; \
    if (thrown_)                                                                                    \
      EXPECT_NE(what_.find(needle), std::string::npos)                                              \
          << #stmt " threw '" << what_ << "', which does not name '" << (needle) << "'";            \
  } while (0)
