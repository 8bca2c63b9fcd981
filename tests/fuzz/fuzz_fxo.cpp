// libFuzzer target: bytes -> effect::ReadEffect -> Listing (which disassembles every shader blob it finds).
// Oracle besides crashes: what the reader accepts lists without failing, and a binary that does not start with
// the effect tag is rejected.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>

#include "compiler/effect/effect.h"

using namespace hlslc;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1 << 20)) return 0;
  std::span<const uint8_t> bytes(data, size);
  std::string err;
  auto b = effect::ReadEffect(bytes, err);
  if (!b) {
    if (err.empty()) std::abort();  // a rejection always says why
    return 0;
  }
  if (!effect::IsEffectBinary(bytes)) std::abort();
  std::string listing = effect::Listing(*b);
  (void)listing;
  return 0;
}
