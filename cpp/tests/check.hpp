// A minimal test harness for the C++ tests: CHECK records a failure and goes
// on; main returns the failure count, which ctest reads as pass or fail.
#pragma once

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>

namespace graspopt_test {
inline int& failures() {
  static int count = 0;
  return count;
}
inline int& checks() {
  static int count = 0;
  return count;
}
inline void record(bool ok, const char* expr, const char* file, int line, const std::string& detail = "") {
  ++checks();
  if (!ok) {
    ++failures();
    std::fprintf(stderr, "%s:%d: CHECK failed: %s %s\n", file, line, expr, detail.c_str());
  }
}
inline int finish(const char* name) {
  std::printf("%s: %d checks, %d failed\n", name, checks(), failures());
  return failures() == 0 ? 0 : 1;
}
}  // namespace graspopt_test

#define CHECK(cond) ::graspopt_test::record(static_cast<bool>(cond), #cond, __FILE__, __LINE__)
#define CHECK_NEAR(a, b, tol)                                                                      \
  do {                                                                                             \
    const double va_ = (a), vb_ = (b);                                                             \
    ::graspopt_test::record(std::abs(va_ - vb_) <= (tol), #a " ~ " #b, __FILE__, __LINE__,         \
                            "(" + std::to_string(va_) + " vs " + std::to_string(vb_) + ")");      \
  } while (0)
// The statement must throw std::invalid_argument whose message contains `needle`.
#define CHECK_INVALID(stmt, needle)                                                                \
  do {                                                                                             \
    bool thrown_ = false;                                                                          \
    std::string what_;                                                                             \
    try {                                                                                          \
      stmt;                                                                                        \
    } catch (const std::invalid_argument& e) {                                                     \
      thrown_ = true;                                                                              \
      what_ = e.what();                                                                            \
    }                                                                                              \
    ::graspopt_test::record(thrown_ && what_.find(needle) != std::string::npos,                    \
                            "invalid_argument naming '" needle "' from " #stmt, __FILE__, __LINE__, \
                            "(got: '" + what_ + "')");                                             \
  } while (0)
