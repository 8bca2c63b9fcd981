// Swizzle legalisation: the fewest legal-swizzle movs for a lane mapping (lanes.h).
#include "compiler/codegen/lanes.h"

#include <bit>
#include <cstddef>

namespace hlslc::codegen {

using std::size_t;

std::vector<std::pair<uint8_t, std::array<int8_t, 4>>> CoverLanes(const std::array<int8_t, 4>& lanes) {
  static constexpr int8_t kLegal[8][4] = {{0, 1, 2, 3}, {1, 2, 0, 3}, {2, 0, 1, 3}, {3, 2, 1, 0},
                                          {0, 0, 0, 0}, {1, 1, 1, 1}, {2, 2, 2, 2}, {3, 3, 3, 3}};
  uint8_t need = 0, fits[8] = {};
  for (int l = 0; l < 4; ++l)
    if (lanes[size_t(l)] >= 0) need = uint8_t(need | (1 << l));
  for (int k = 0; k < 8; ++k)
    for (int l = 0; l < 4; ++l)
      if (lanes[size_t(l)] >= 0 && lanes[size_t(l)] == kLegal[k][l]) fits[k] = uint8_t(fits[k] | (1 << l));
  int best = -1, bestCount = 9;
  for (int set = 1; set < 256; ++set) {  // the smallest set of patterns covering every needed lane
    uint8_t covered = 0;
    for (int k = 0; k < 8; ++k)
      if (set & (1 << k)) covered = uint8_t(covered | fits[k]);
    const int count = std::popcount(unsigned(set));
    if ((covered & need) == need && count < bestCount) best = set, bestCount = count;
  }
  std::vector<std::pair<uint8_t, std::array<int8_t, 4>>> groups;
  uint8_t done = 0;
  for (int k = 0; k < 8 && best > 0; ++k) {
    if (!(best & (1 << k))) continue;
    uint8_t mask = uint8_t(fits[k] & need & ~done);
    if (!mask) continue;
    std::array<int8_t, 4> read{-1, -1, -1, -1};
    for (int l = 0; l < 4; ++l)
      if (mask & (1 << l)) read[size_t(l)] = lanes[size_t(l)];
    groups.push_back({mask, read});
    done = uint8_t(done | mask);
  }
  return groups;
}

}  // namespace hlslc::codegen
