// nrm's algorithm, shared by the interpreter (vm/exec/ops-inl.h, every SIMD target) and the JIT's out-of-line
// helper (vm/jit/adapter.cpp), so the two give the same bits by construction.
#pragma once

#include <cmath>
#include <limits>

namespace hlslc::vm {

// nrm: v * 1/sqrt(x*x + y*y + z*z). Where the sum overflows or leaves the normal range, the vector is scaled by a
// power of two first (exact), so the length stays right across the whole float range; elsewhere the result is
// the plain formula's, bit for bit. The zero vector gives 0 (Wine test_nrm_instruction); NaN stays NaN.
template <class T> inline void Normalize(T x, T y, T z, T w, T& ox, T& oy, T& oz, T& ow) {
  T f = x * x + y * y + z * z;
  if (f == 0 || !(f >= std::numeric_limits<T>::min()) || std::isinf(f)) {
    T m = std::fmax(std::fabs(x), std::fmax(std::fabs(y), std::fabs(z)));
    if (m == 0 || std::isnan(f) || std::isinf(m)) {
      T s = f == 0 ? 0 : 1 / std::sqrt(f);
      ox = x * s, oy = y * s, oz = z * s, ow = w * s;
      return;
    }
    int e;
    std::frexp(m, &e);
    x = std::ldexp(x, -e), y = std::ldexp(y, -e), z = std::ldexp(z, -e);
    T s = 1 / std::sqrt(x * x + y * y + z * z);
    ox = x * s, oy = y * s, oz = z * s;
    ow = std::ldexp(w, -e) * s;
    return;
  }
  T s = 1 / std::sqrt(f);
  ox = x * s, oy = y * s, oz = z * s, ow = w * s;
}

}  // namespace hlslc::vm
