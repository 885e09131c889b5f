#pragma once
// Several aircraft per instruction. The flight model's arithmetic is written once for a number
// type T that is either double (one aircraft) or Lanes (kLanes aircraft, one in each lane of a
// GCC vector, so that one AVX-512 instruction works on all of them). The functions here give the
// two types one vocabulary: sqrt_of, ceil_of, abs_of, max_of, select, all_of and lane access. One
// aircraft may also put two of its numbers side by side in a Pair, where the same code does
// the work of both at once (the alpha and beta planes of dynamics/model_kernel.hpp).
//
// Each operation on Lanes is the IEEE operation on every lane, so lane i gets exactly the bits
// that the same code gives for double on aircraft i (the model is built without floating-point
// contraction: dynamics/CMakeLists.txt). Conditions are masks: a comparison of Lanes gives a
// LaneMask (all ones in a lane where it holds), combined with & and |, never && and ||.
//
// Everything taking or returning Lanes is always inlined: such a function has no out-of-line
// copy whose calling convention could differ between the x86-64-v3 and baseline builds.
//
// The CPU is chosen here, once, at build time. On x86-64 the kernel's entry points (heun_step,
// advance_frame) are compiled for x86-64-v4, x86-64-v3 and the baseline and the loader picks one
// (DISNODE_KERNEL_TARGETS), and a Pair's sqrt is one SSE2 instruction. Elsewhere, or with
// DISNODE_PORTABLE_KERNEL (the CMake option of that name), the same code is compiled once for
// the target with GCC vector extensions and plain loops only; every operation is still the IEEE
// one, so the bits are those of the x86 path. DISNODE_KERNEL_ARCH (say "x86-64-v3") builds the
// entry points for that one x86 level instead of the three, so that a test can fly each clone.

#include <cmath>
#include <cstdint>
#include <type_traits>

#if defined(__x86_64__) && !defined(DISNODE_PORTABLE_KERNEL)
#define DISNODE_X86_KERNEL 1
#include <emmintrin.h>
#if defined(DISNODE_KERNEL_ARCH)
#define DISNODE_KERNEL_TARGETS gnu::target("arch=" DISNODE_KERNEL_ARCH)
#else
#define DISNODE_KERNEL_TARGETS gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")
#endif
#else
#define DISNODE_X86_KERNEL 0
#define DISNODE_KERNEL_TARGETS
#endif

namespace disnode::dyn {

// Aircraft per Lanes value: 8 doubles fill an AVX-512 register (two AVX2 registers, four SSE2
// ones on the baseline); measured faster than 4 with AVX-512 (docs/performance.md).
inline constexpr int kLanes = 8;

// One double per aircraft.
using Lanes = double __attribute__((vector_size(kLanes * sizeof(double))));

// Half as many: one AVX2 register. The x86-64-v3 clone flies a batch of kLanes as two of these,
// since its sixteen registers hold only eight Lanes values and the kernel spilt to the stack.
using HalfLanes = double __attribute__((vector_size(kLanes / 2 * sizeof(double))));

// Two numbers of one aircraft side by side, in one SSE2 register.
using Pair = double __attribute__((vector_size(2 * sizeof(double))));

// One condition per aircraft: all ones where it holds, 0 where it does not.
using LaneMask = std::int64_t __attribute__((vector_size(kLanes * sizeof(double))));

// The condition type of number type T: bool for double, LaneMask for Lanes.
template <class T>
using MaskOf = decltype(T{} < T{});

// Aircraft in one value of type T (number or condition).
template <class T>
inline constexpr int kLaneCount = 1;
template <>
inline constexpr int kLaneCount<Lanes> = kLanes;
template <>
inline constexpr int kLaneCount<LaneMask> = kLanes;
template <>
inline constexpr int kLaneCount<HalfLanes> = kLanes / 2;
template <>
inline constexpr int kLaneCount<MaskOf<HalfLanes>> = kLanes / 2;

// Lanes or HalfLanes, and their conditions.
template <class V>
concept LaneVector = std::is_same_v<V, Lanes> || std::is_same_v<V, HalfLanes>;
template <class M>
concept LaneCondition = std::is_same_v<M, LaneMask> || std::is_same_v<M, MaskOf<HalfLanes>>;

[[gnu::always_inline]] inline double sqrt_of(double x) {
  return std::sqrt(x);
}
template <LaneVector V>
[[gnu::always_inline]] inline V sqrt_of(V x) {
  for (int i = 0; i < kLaneCount<V>; ++i) x[i] = std::sqrt(x[i]);  // one vsqrtpd: -fno-math-errno
  return x;
}

[[gnu::always_inline]] inline Pair sqrt_of(Pair x) {
#if DISNODE_X86_KERNEL
  return reinterpret_cast<Pair>(_mm_sqrt_pd(reinterpret_cast<__m128d>(x)));  // one sqrtpd
#else
  for (int i = 0; i < 2; ++i) x[i] = std::sqrt(x[i]);
  return x;
#endif
}

[[gnu::always_inline]] inline double ceil_of(double x) {
  return std::ceil(x);
}
template <LaneVector V>
[[gnu::always_inline]] inline V ceil_of(V x) {
  // lane by lane: one rounding instruction each (GCC makes no vector one without
  // -fno-trapping-math), for the few numbers a frame rounds
  for (int i = 0; i < kLaneCount<V>; ++i) x[i] = std::ceil(x[i]);
  return x;
}

[[gnu::always_inline]] inline double abs_of(double x) {
  return std::abs(x);
}
template <LaneVector V>
[[gnu::always_inline]] inline V abs_of(V x) {
  return reinterpret_cast<V>(reinterpret_cast<MaskOf<V>>(x) & INT64_MAX);  // clears the sign
}

// The larger of a and b; b where they are unordered (as std::max(a, b) with a NaN a).
[[gnu::always_inline]] inline double max_of(double a, double b) {
  return a < b ? b : a;
}
template <LaneVector V>
[[gnu::always_inline]] inline V max_of(V a, V b) {
  return a < b ? b : a;
}

// a where the condition holds, else b.
[[gnu::always_inline]] inline double select(bool condition, double a, double b) {
  return condition ? a : b;
}
template <LaneVector V>
[[gnu::always_inline]] inline V select(MaskOf<V> condition, V a, V b) {
  return condition ? a : b;
}

[[gnu::always_inline]] inline bool all_of(bool condition) {
  return condition;
}
template <LaneCondition M>
[[gnu::always_inline]] inline bool all_of(M condition) {
  // the lanes ANDed together, no branch a lane: a lane is all ones or 0
  std::int64_t all = -1;
  for (int i = 0; i < kLaneCount<M>; ++i) all &= condition[i];
  return all != 0;
}

// Lanes I... of a and b side by side, a's lanes numbered from 0 and b's from kLaneCount<V>: one
// shuffle instruction where the CPU has it.
template <int... I, LaneVector V>
[[gnu::always_inline]] inline V shuffled(V a, V b) {
  return __builtin_shufflevector(a, b, I...);
}

// Lane i of a value (the value itself for double).
[[gnu::always_inline]] inline double lane(double x, int) {
  return x;
}
template <LaneVector V>
[[gnu::always_inline]] inline double lane(V x, int i) {
  return x[i];
}
[[gnu::always_inline]] inline bool lane(bool condition, int) {
  return condition;
}
template <LaneCondition M>
[[gnu::always_inline]] inline bool lane(M condition, int i) {
  return condition[i] != 0;
}

// Sets lane i of x to value.
[[gnu::always_inline]] inline void set_lane(double& x, int, double value) {
  x = value;
}
template <LaneVector V>
[[gnu::always_inline]] inline void set_lane(V& x, int i, double value) {
  x[i] = value;
}

}  // namespace disnode::dyn
