// Shared helpers of the libFuzzer targets (tests/fuzz, docs/fuzzing.md).
#pragma once
#include <cstdio>
#include <cstdlib>
#include <string>

namespace hlslc::fuzz {

// An oracle failed: the input is valid for one stage and rejected or changed by another. Abort so libFuzzer
// records the input (crash-*), with the reason on stderr.
[[noreturn]] inline void Fail(const std::string& what) {
  std::fprintf(stderr, "hlslc fuzz oracle: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

// HLSLC_FUZZ_NO_ORACLES=1 turns the cross-stage checks off (only crashes and sanitizer reports count).
inline bool Oracles() {
  static const bool on = [] {
    const char* e = std::getenv("HLSLC_FUZZ_NO_ORACLES");
    return !(e && *e && *e != '0');
  }();
  return on;
}

}  // namespace hlslc::fuzz
