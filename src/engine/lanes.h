// Four doubles at once (one AVX register), for speed: the sphere tests of
// Scene::intersect and the path tracer's four paths in flight (chapter "path
// tracing", section "Four paths in flight"). GCC's vector extension: +, -, *, /,
// comparisons and ?: act lane by lane, each one instruction.
//
// The scalar overloads let one template serve double and Lanes alike (see
// sampling.h), so that the four-lane code computes exactly what the scalar code
// computes: the same operations in the same order, the same bits. That needs every
// operation rounded as written: the build turns off fusing a * b + c into one
// rounding (-ffp-contract=off, CMakeLists.txt), which the compiler would otherwise
// do in different places for double and for Lanes.
#pragma once
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#ifdef __AVX__
#include <immintrin.h>
#endif

#include "core/rng.h"
#include "core/vec3.h"

namespace edubpt {

using Lanes = double __attribute__((vector_size(4 * sizeof(double))));
using LaneMask = std::int64_t __attribute__((vector_size(4 * sizeof(double))));  // -1 or 0
using LaneBits = std::uint64_t __attribute__((vector_size(4 * sizeof(double))));

inline Lanes load_lanes(const double* p) {
    Lanes v;
    std::memcpy(&v, p, sizeof v);  // an unaligned load
    return v;
}
inline Lanes splat(double x) { return Lanes{x, x, x, x}; }
inline bool any(LaneMask m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }
// Bit k set where lane k of m is.
inline std::uint64_t lane_bits(LaneMask m) {
#ifdef __AVX__
    return static_cast<std::uint64_t>(_mm256_movemask_pd((__m256d)m));
#else
    return (m[0] & 1) | (m[1] & 2) | (m[2] & 4) | (m[3] & 8);
#endif
}

// The lanes set in m, lowest first: for (int k : lanes_in(m)). A loop over the
// lanes that need something, instead of a branch per lane that the processor
// would mispredict (whether a lane has ended is a coin toss).
struct lanes_in {
    std::uint64_t bits;
    explicit lanes_in(LaneMask m) : bits(lane_bits(m)) {}
    struct iterator {
        std::uint64_t bits;
        int operator*() const { return std::countr_zero(bits); }
        iterator& operator++() { bits &= bits - 1; return *this; }
        bool operator!=(const iterator& o) const { return bits != o.bits; }
    };
    iterator begin() const { return {bits}; }
    iterator end() const { return {0}; }
};

// a where m, else b.
inline Lanes select(LaneMask m, Lanes a, Lanes b) { return m ? a : b; }
inline double select(bool m, double a, double b) { return m ? a : b; }
// Masks chosen and combined: m ? a : b, and a and not b.
inline LaneMask select_mask(LaneMask m, LaneMask a, LaneMask b) { return (m & a) | (~m & b); }
inline bool select_mask(bool m, bool a, bool b) { return m ? a : b; }
inline LaneMask and_not(LaneMask a, LaneMask b) { return a & ~b; }
inline bool and_not(bool a, bool b) { return a && !b; }

inline Lanes lane_sqrt(Lanes v) {
#ifdef __AVX__
    return _mm256_sqrt_pd(v);  // the extension has no sqrt of its own
#else
    for (int i = 0; i < 4; ++i) v[i] = std::sqrt(v[i]);
    return v;
#endif
}
inline double lane_sqrt(double v) { return std::sqrt(v); }

// std::copysign(magnitude, sign) in each lane: the sign bit of `sign`, the rest of `magnitude`.
inline Lanes lane_copysign(Lanes magnitude, Lanes sign) {
    const LaneMask sign_bit = (LaneMask)splat(-0.0);
    return (Lanes)(((LaneMask)magnitude & ~sign_bit) | ((LaneMask)sign & sign_bit));
}
inline Lanes lane_copysign(double magnitude, Lanes sign) { return lane_copysign(splat(magnitude), sign); }
inline double lane_copysign(double magnitude, double sign) { return std::copysign(magnitude, sign); }
// The same for a magnitude >= 0 or NaN (a square root), in two steps instead of
// three: a NaN stays NaN whatever its sign bit.
inline Lanes with_sign_of(Lanes magnitude, Lanes sign) {
    return (Lanes)((LaneMask)magnitude | ((LaneMask)sign & (LaneMask)splat(-0.0)));
}

// std::abs in each lane: the sign bit cleared.
inline Lanes lane_abs(Lanes v) { return (Lanes)((LaneMask)v & ~(LaneMask)splat(-0.0)); }

// std::nearbyint in each lane (round to nearest, ties to even).
inline Lanes lane_round(Lanes v) {
#ifdef __AVX__
    return _mm256_round_pd(v, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
#else
    for (int i = 0; i < 4; ++i) v[i] = std::nearbyint(v[i]);
    return v;
#endif
}
inline double lane_round(double v) { return std::nearbyint(v); }

// std::max(a, b) = (a < b) ? b : a, also for NaN.
inline Lanes lane_max(Lanes a, Lanes b) { return select(a < b, b, a); }
inline Lanes lane_max(double a, Lanes b) { return lane_max(splat(a), b); }
inline double lane_max(double a, double b) { return a < b ? b : a; }

// Eight doubles, one AVX-512 register: for the sphere tests (TestLanes, below), only
// where the processor has AVX-512.
#ifdef __AVX512F__
using WideLanes = double __attribute__((vector_size(8 * sizeof(double))));
using WideMask = std::int64_t __attribute__((vector_size(8 * sizeof(double))));  // -1 or 0
using WideBits = std::uint64_t __attribute__((vector_size(8 * sizeof(double))));
inline std::uint64_t lane_bits(WideMask m) {
    return static_cast<std::uint64_t>(_mm512_cmpneq_epi64_mask((__m512i)m, _mm512_setzero_si512()));
}
// Lanes lo then hi, as eight; and the low and the high four of eight.
inline WideLanes join(Lanes lo, Lanes hi) { return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7); }
inline Lanes low_half(WideLanes v) { return __builtin_shufflevector(v, v, 0, 1, 2, 3); }
inline Lanes high_half(WideLanes v) { return __builtin_shufflevector(v, v, 4, 5, 6, 7); }
inline WideLanes select(WideMask m, WideLanes a, WideLanes b) { return m ? a : b; }
inline WideMask select_mask(WideMask m, WideMask a, WideMask b) { return (m & a) | (~m & b); }
inline WideMask and_not(WideMask a, WideMask b) { return a & ~b; }
inline WideLanes lane_sqrt(WideLanes v) {
    return _mm512_mask_sqrt_pd(v, 0xff, v);  // (_mm512_sqrt_pd: a false warning in GCC 12)
}
inline WideLanes with_sign_of(WideLanes magnitude, WideLanes sign) {
    const WideMask sign_bit = (WideMask{} + 1) << 63;  // -0.0's bits in every lane
    return (WideLanes)((WideMask)magnitude | ((WideMask)sign & sign_bit));
}
#endif

// The lanes of the scene's sphere tests (SceneLanes: the shadow rays, nearest_hits,
// enclosing_spheres), kTestLanes of them: eight where the processor has AVX-512
// (these tests cost no more in eight lanes than in four there, square root and
// division included), four where it has not (GCC 12 then computes a comparison or
// a select of eight doubles one lane at a time).
#ifdef __AVX512F__
using TestLanes = WideLanes;
using TestMask = WideMask;
using TestBits = WideBits;
// Four lanes' values twice, side by side; the two halves of eight bits or'ed.
inline TestLanes repeat_for_test(Lanes v) { return join(v, v); }
inline LaneBits fold_halves(WideBits v) {
    return __builtin_shufflevector(v, v, 0, 1, 2, 3) | __builtin_shufflevector(v, v, 4, 5, 6, 7);
}
#else
using TestLanes = Lanes;
using TestMask = LaneMask;
using TestBits = LaneBits;
inline TestLanes repeat_for_test(Lanes v) { return v; }
inline LaneBits fold_halves(LaneBits v) { return v; }
#endif
constexpr int kTestLanes = sizeof(TestLanes) / sizeof(double);
template <class V>
V load_as(const void* p) {
    V v;
    std::memcpy(&v, p, sizeof v);  // an unaligned load
    return v;
}

// Four 3-vectors, one per lane.
struct LaneVec3 {
    Lanes x, y, z;
};

// Vec3's arithmetic (glm::dvec3, vec3.h), lane by lane, in GLM's order
// (glm/detail/func_geometric.inl): dot is (a.x * b.x + a.y * b.y) + a.z * b.z.
inline LaneVec3 operator+(const LaneVec3& a, const LaneVec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline LaneVec3 operator+(const Vec3& a, const LaneVec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline LaneVec3 operator-(const LaneVec3& a, const LaneVec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline LaneVec3 operator-(const Vec3& a, const LaneVec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline LaneVec3 operator-(const LaneVec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline LaneVec3 operator*(const Vec3& v, Lanes s) { return {v.x * s, v.y * s, v.z * s}; }
inline LaneVec3 operator*(const LaneVec3& v, Lanes s) { return {v.x * s, v.y * s, v.z * s}; }
inline LaneVec3 operator*(const LaneVec3& v, double s) { return {v.x * s, v.y * s, v.z * s}; }
inline Lanes dot(const LaneVec3& a, const LaneVec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Lanes dot(const LaneVec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Lanes length_squared(const LaneVec3& v) { return dot(v, v); }
inline LaneMask is_black(const LaneVec3& v) { return (v.x == 0) & (v.y == 0) & (v.z == 0); }
inline LaneVec3 normalize(const LaneVec3& v) {
    const Lanes inv = 1.0 / lane_sqrt(dot(v, v));  // as glm::normalize: v * inversesqrt(dot(v, v))
    return {v.x * inv, v.y * inv, v.z * inv};
}

// Four Lanes r0 .. r3 transposed: out[k] = {r0[k], r1[k], r2[k], r3[k]}, a 4 x 4
// transpose in eight shuffles. It is its own inverse: four rows become four Lanes,
// and four Lanes four rows.
inline void transpose(Lanes r0, Lanes r1, Lanes r2, Lanes r3, Lanes out[4]) {
    using Index = LaneMask;
    const Lanes t0 = __builtin_shuffle(r0, r1, Index{0, 4, 2, 6}), t1 = __builtin_shuffle(r0, r1, Index{1, 5, 3, 7});
    const Lanes t2 = __builtin_shuffle(r2, r3, Index{0, 4, 2, 6}), t3 = __builtin_shuffle(r2, r3, Index{1, 5, 3, 7});
    out[0] = __builtin_shuffle(t0, t2, Index{0, 1, 4, 5});
    out[1] = __builtin_shuffle(t1, t3, Index{0, 1, 4, 5});
    out[2] = __builtin_shuffle(t0, t2, Index{2, 3, 6, 7});
    out[3] = __builtin_shuffle(t1, t3, Index{2, 3, 6, 7});
}
// Four rows of four doubles, rows[k] = {a, b, c, d} for lane k, turned into the
// four Lanes {a0, a1, a2, a3}, {b0, ...}, ...
inline void transpose(const double* const rows[4], Lanes out[4]) {
    transpose(load_lanes(rows[0]), load_lanes(rows[1]), load_lanes(rows[2]), load_lanes(rows[3]), out);
}
// kTestLanes such rows as four TestLanes (eight: two transposes, joined).
inline void transpose_rows(const double* const rows[kTestLanes], TestLanes out[4]) {
#ifdef __AVX512F__
    Lanes lo[4], hi[4];
    transpose(rows, lo), transpose(rows + 4, hi);
    for (int i = 0; i < 4; ++i) out[i] = join(lo[i], hi[i]);
#else
    transpose(rows, out);
#endif
}

// The sobol sampler's numbers (core/rng.h) as four lanes of bits hold them.
struct LaneSobolBits {
    using U64 = LaneBits;
    using U32 = std::uint32_t __attribute__((vector_size(4 * sizeof(std::uint32_t))));
    // reverse_bits() in the lanes. With GFNI, two instructions instead of some twenty:
    // each byte's bits mirrored by one affine map over GF(2) (the matrix
    // 0x8040201008040201, the identity's rows reversed), then each lane's four bytes
    // reversed by one shuffle.
    static U32 reverse(U32 x) {
#ifdef __GFNI__
        const __m128i mirror = _mm_set1_epi64x(0x8040201008040201);
        const __m128i bytes_mirrored = _mm_gf2p8affine_epi64_epi8((__m128i)x, mirror, 0);
        const __m128i each_lane_reversed = _mm_setr_epi8(3, 2, 1, 0, 7, 6, 5, 4, 11, 10, 9, 8, 15, 14, 13, 12);
        return (U32)_mm_shuffle_epi8(bytes_mirrored, each_lane_reversed);
#else
        return sobol::reverse_bits(x);
#endif
    }
    static U32 low(U64 x) { return __builtin_convertvector(x, U32); }
    static U64 wide(U32 x) { return __builtin_convertvector(x, U64); }
    static Lanes real(U64 x) { return __builtin_convertvector(x, Lanes); }
};

// Rng::uniform() and Rng::uniform2() of four streams at once: lane k draws what an
// Rng with state {state[k], key[k], mirrored_pass[k], sampler} would draw, with the
// same arithmetic in the lanes.
struct LaneRng {
    LaneBits state;
    LaneBits key{}, mirrored_pass{};
    Sampler sampler = Sampler::Independent;
    using Pair = sobol::PairOf<Lanes>;
    // (The sobol sampler's numbers out of line, so that the independent ones inline.)
    Lanes uniform() {
        if (sampler == Sampler::Sobol) return sobol_uniform();
        state += kSplitMixIncrement;
        return __builtin_convertvector(splitmix_mix(state) >> 11, Lanes) * 0x1.0p-53;
    }
    Pair uniform2() {
        if (sampler == Sampler::Sobol) return sobol_uniform2();
        const Lanes u1 = uniform();
        return {u1, uniform()};
    }
    // Moves on as uniform() does, without computing the numbers.
    void skip() { state += LaneBits{} + (sampler == Sampler::Sobol ? 1 : kSplitMixIncrement); }

private:
    [[gnu::noinline]] Lanes sobol_uniform() {
        const LaneBits dimension = state;
        state += 1;
        return sobol::dimension_of<LaneSobolBits>(key, mirrored_pass, dimension);
    }
    [[gnu::noinline]] Pair sobol_uniform2() {
        const LaneBits pair = (state + 1) / 2;  // the next whole pair of dimensions
        state = 2 * pair + 2;
        return sobol::point<LaneSobolBits>(key, mirrored_pass, pair);
    }
};

}  // namespace edubpt
