// Checks the shaders hlslc compiled at build time: the first token of each is its version token.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

typedef unsigned char BYTE;
#include "plain.h"
#include "tint.h"

static uint32_t FirstToken(const BYTE* b) {
  return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
}

int main() {
  std::ifstream in(TINT_PS30, std::ios::binary);
  std::vector<BYTE> cso((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  bool ok = FirstToken(g_tint) == 0xFFFF0200u && FirstToken(g_plain) == 0xFFFE0200u && cso.size() >= 4 &&
            FirstToken(cso.data()) == 0xFFFF0300u;
  std::printf("tint.h: %08X (%zu bytes), plain.h: %08X (%zu bytes), tint_ps30.cso: %08X (%zu bytes): %s\n",
              FirstToken(g_tint), sizeof g_tint, FirstToken(g_plain), sizeof g_plain,
              cso.size() >= 4 ? FirstToken(cso.data()) : 0u, cso.size(), ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
