// Internal to the renderer and textures: 8-lane float/int vectors (GCC/Clang vector extensions),
// compiled to SSE2/AVX on x86-64 and NEON on ARM. Every lane runs the same IEEE single-precision
// operations as scalar code would, so results do not depend on the instruction set.
#pragma once

#include <cstdint>
#include <cstring>

// The 32-byte vectors never cross a non-inlined call boundary, so the ABI note does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace dsvio::sim::simd {

// 4 lanes: native on SSE2 and NEON. 8 lanes: native with AVX2 (the renderer dispatches at run
// time); elsewhere GCC splits them, slowly (comparisons become scalar), so default code uses F4.
typedef float F4 __attribute__((vector_size(16)));
typedef std::int32_t I4 __attribute__((vector_size(16)));
typedef std::uint32_t U4 __attribute__((vector_size(16)));
typedef float F8 __attribute__((vector_size(32)));
typedef std::int32_t I8 __attribute__((vector_size(32)));
typedef std::uint32_t U8 __attribute__((vector_size(32)));

// The int and unsigned vector types of a float vector type.
template <typename VF>
struct Lanes;
template <>
struct Lanes<F4> {
  typedef I4 VI;
  typedef U4 VU;
  static constexpr int kCount = 4;
};
template <>
struct Lanes<F8> {
  typedef I8 VI;
  typedef U8 VU;
  static constexpr int kCount = 8;
};

template <typename V, typename T>
inline V load(const T* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <typename V, typename T>
inline void store(T* p, const V& v) {
  std::memcpy(p, &v, sizeof v);
}
template <typename V, typename T>
inline V splat(T x) {
  return V{} + x;
}

// In the operand order of maxps/minps (std::max's signed-zero rule would need a branch).
template <typename V>
inline V max(const V& a, const V& b) {
  return a > b ? a : b;
}
template <typename V>
inline V min(const V& a, const V& b) {
  return a < b ? a : b;
}
template <typename V>
inline V abs(const V& a) {
  return a < 0.0f ? -a : a;
}
template <typename VU, typename VI>
inline VU asUnsigned(const VI& v) {
  VU u;
  std::memcpy(&u, &v, sizeof u);
  return u;
}
template <typename VI, typename VU>
inline VI asSigned(const VU& v) {
  VI i;
  std::memcpy(&i, &v, sizeof i);
  return i;
}

// Any lane of a comparison mask set.
template <typename VI>
inline bool any(const VI& mask) {
  std::uint64_t w[sizeof(VI) / 8];
  std::memcpy(w, &mask, sizeof w);
  std::uint64_t acc = 0;
  for (std::uint64_t x : w) acc |= x;
  return acc != 0;
}

// Square root lane by lane (correctly rounded, as std::sqrt; the compiler may vectorize it).
template <typename VF>
inline VF sqrtLanes(const VF& x) {
  VF r;
  for (int i = 0; i < static_cast<int>(sizeof(VF) / sizeof(float)); ++i)
    r[i] = __builtin_sqrtf(x[i]);
  return r;
}

// floor() as integers, for |x| < 2^31: truncate, then step down where that rounded up.
template <typename VF, typename VI = typename Lanes<VF>::VI>
inline VI floorToInt(const VF& x) {
  const VI t = __builtin_convertvector(x, VI);
  return t + (x < __builtin_convertvector(t, VF));  // a true comparison is -1
}

}  // namespace dsvio::sim::simd
