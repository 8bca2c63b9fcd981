// Swizzle legalisation for profiles without arbitrary swizzles (ps_2_0, ps_2_x without the caps bit), internal
// to code generation (select.cpp).
#pragma once
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace hlslc::codegen {

// The fewest movs that read `lanes` (lane l takes source component lanes[l], -1: not needed) with ps_2_0's
// swizzles (identity, the replicates, .yzxw, .zxyw, .wzyx): each group is a write mask and the lanes it reads.
// `float3 n = t.xzy` is two movs (r.x = t.x, r.yz = t.wzyx) instead of three replicates.
std::vector<std::pair<uint8_t, std::array<int8_t, 4>>> CoverLanes(const std::array<int8_t, 4>& lanes);

}  // namespace hlslc::codegen
