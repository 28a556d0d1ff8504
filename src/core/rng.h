// Reproducible random numbers. Every pixel and pass gets its own stream,
// derived from (seed, stream id), so an image does not depend on how many
// threads rendered it. Two samplers make them (chapter 10, "Stratified samples"):
// independent numbers (the lecture's) and a stratified low-discrepancy sequence.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#ifdef __GFNI__
#include <immintrin.h>
#endif

namespace edubpt {

// Independent: every number on its own (SplitMix64), the lecture's and the default.
// Sobol: the d-th number a pixel draws in pass p is dimension d of pass p's point of
// a per-pixel, per-dimension scrambled (0,2)-sequence: over a pixel's passes every
// dimension, and every pair (2j, 2j+1), is stratified.
enum class Sampler { Independent, Sobol };
inline const char* sampler_name(Sampler s) { return s == Sampler::Sobol ? "sobol" : "independent"; }
// The sampler named "independent" or "sobol"; nothing for any other name.
inline std::optional<Sampler> parse_sampler(const std::string& name) {
    if (name == "independent") return Sampler::Independent;
    if (name == "sobol") return Sampler::Sobol;
    return std::nullopt;
}

// SplitMix64's increment and finaliser (Steele, Lea and Flood 2014), for a number or
// for lanes of them (engine/lanes.h).
inline constexpr std::uint64_t kSplitMixIncrement = 0x9e3779b97f4a7c15ULL;
template <class U64>
U64 splitmix_mix(U64 z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

// The scrambled (0,2)-sequence (Owen 1995; Burley 2020, "Practical hash-based Owen
// scrambling"): Sobol's first two dimensions, each point's index shuffled and each
// coordinate scrambled by a nested uniform scramble, seeded per pixel and dimension.
// Every function here is plain integer arithmetic on U32 (or U64), a number or lanes
// of numbers (engine/lanes.h), but for the Bits types' reverse(), which takes GFNI's
// one instruction where the processor has it: both compute the same bits.
namespace sobol {

template <class U32>
U32 reverse_bits(U32 x) {
    x = (x << 16) | (x >> 16);
    x = ((x & 0x00ff00ffu) << 8) | ((x & 0xff00ff00u) >> 8);
    x = ((x & 0x0f0f0f0fu) << 4) | ((x & 0xf0f0f0f0u) >> 4);
    x = ((x & 0x33333333u) << 2) | ((x & 0xccccccccu) >> 2);
    return ((x & 0x55555555u) << 1) | ((x & 0xaaaaaaaau) >> 1);
}

// Sobol's dimension 1, whose generator matrix is Pascal's triangle mod 2: column j
// (index bit j) is c_j, c_0 = 2^31, c_(j+1) = c_j xor (c_j >> 1), so bit 31 - k of c_j
// is C(j, k) mod 2; dimension 0 is van der Corput's, column j = 2^(31 - j): the
// index's bits mirrored. Both are kept mirrored here (bit 31 - k of the fraction at
// bit k), the form the scramble works on: dimension 0 is then the index itself, and
// bit k of dimension 1 the xor of the index's bits j with C(j, k) odd, that is (Lucas'
// theorem) with every bit of k set in j: a sum over supersets, one step per bit of k.
template <class U32>
U32 mirrored_dimension1(U32 i) {
    i ^= (i >> 1) & 0x55555555u;
    i ^= (i >> 2) & 0x33333333u;
    i ^= (i >> 4) & 0x0f0f0f0fu;
    i ^= (i >> 8) & 0x00ff00ffu;
    return i ^ ((i >> 16) & 0x0000ffffu);
}

// A nested uniform scramble (Owen's), on mirrored bits: each bit of the fraction is
// flipped or not by a hash of the bits above it, so on the mirrored bits every bit
// depends only on the bits below it. Adding, multiplying by an odd number and
// xoring with a multiple by an even number are such maps.
template <class U32>
U32 mirrored_owen_scramble(U32 x, U32 seed) {
    x += seed;
    x *= (seed >> 1) | 1u;
    x ^= x * 0x9e3779b8u;
    x += seed * 0x94d049bbu;
    x ^= x * 0xbf58476cu;
    x ^= x * 0x7f4a7c14u;
    return x;
}

template <class Real>
struct PairOf {
    Real u1, u2;
};

// Numbers as Bits holds them: the types U64 and U32, low() the low 32 bits of a U64,
// wide() a U32 as a U64, real() a U64 (below 2^53) as a double, exactly, and
// reverse() a U32's bits mirrored (reverse_bits).
struct ScalarBits {
    using U64 = std::uint64_t;
    using U32 = std::uint32_t;
    // With GFNI in a few instructions instead of some twenty, as the lanes' form
    // (LaneSobolBits, engine/lanes.h): each byte's bits mirrored by one affine map over
    // GF(2), then the four bytes swapped.
    static U32 reverse(U32 x) {
#ifdef __GFNI__
        const __m128i bytes_mirrored =
            _mm_gf2p8affine_epi64_epi8(_mm_cvtsi32_si128(static_cast<int>(x)), _mm_set1_epi64x(0x8040201008040201), 0);
        return __builtin_bswap32(static_cast<U32>(_mm_cvtsi128_si32(bytes_mirrored)));
#else
        return reverse_bits(x);
#endif
    }
    static U32 low(U64 x) { return static_cast<U32>(x); }
    static U64 wide(U32 x) { return x; }
    static double real(U64 x) { return static_cast<double>(x); }
};

// What both coordinates of a pass's point share, for the pixel of key `key`, the
// pass's bits mirrored in `mirrored_pass`: the pair's hash, whose low half shuffles the
// index (an Owen scramble of its mirrored bits: passes 0 .. 2^m - 1 stay a block of 2^m
// consecutive points) and whose high half, and that of an odd multiple (`other`),
// seed the two coordinates' scrambles; and the shuffled index.
template <class Bits, class U64 = typename Bits::U64>
struct PairSeeds {
    U64 hash, other;
    typename Bits::U32 index;
    PairSeeds(U64 key, U64 mirrored_pass, U64 pair)
        : hash(splitmix_mix(key + pair * kSplitMixIncrement)), other(hash * 0xd6e8feb86659fd93ULL),
          index(Bits::reverse(mirrored_owen_scramble(Bits::low(mirrored_pass), Bits::low(hash)))) {}
};

// A coordinate from its mirrored bits and its scramble's seed; its 21 bits below the
// sequence's 32, `low_bits`, are random, as a full scramble makes them.
template <class Bits, class U64, class U32>
auto coordinate(U32 mirrored, U64 seed, U64 low_bits) {
    const U32 scrambled = Bits::reverse(mirrored_owen_scramble(mirrored, Bits::low(seed)));
    return Bits::real((Bits::wide(scrambled) << 21) | low_bits) * 0x1.0p-53;
}

// Dimensions (2 pair, 2 pair + 1) of a pass's point: a shuffled, scrambled
// (0,2)-sequence point.
template <class Bits, class U64 = typename Bits::U64>
auto point(U64 key, U64 mirrored_pass, U64 pair) {
    const PairSeeds<Bits> s(key, mirrored_pass, pair);
    using Real = decltype(coordinate<Bits>(s.index, s.hash, s.other));
    return PairOf<Real>{coordinate<Bits>(s.index, s.hash >> 32, (s.other >> 21) & 0x1fffffu),
                        coordinate<Bits>(mirrored_dimension1(s.index), s.other >> 32, s.other & 0x1fffffu)};
}

// Dimension `dimension` alone: the coordinate of point(key, mirrored_pass, dimension /
// 2) that it names, the same bits, without the other one.
template <class Bits, class U64 = typename Bits::U64>
auto dimension_of(U64 key, U64 mirrored_pass, U64 dimension) {
    const PairSeeds<Bits> s(key, mirrored_pass, dimension >> 1);
    const U64 second = dimension & 1;
    return coordinate<Bits>(Bits::low(second) != 0 ? mirrored_dimension1(s.index) : s.index,
                            second != 0 ? s.other >> 32 : s.hash >> 32,
                            second != 0 ? s.other & 0x1fffffu : (s.other >> 21) & 0x1fffffu);
}

}  // namespace sobol

// The stream id of pixel `pixel` in pass `pass` for the independent sampler.
inline std::uint64_t pixel_stream(std::uint64_t pass, std::uint64_t pixel) {
    return (pass << 32) ^ pixel;
}

class Rng {
public:
    // An independent stream (SplitMix64).
    explicit Rng(std::uint64_t seed, std::uint64_t stream = 0)
        : state_(splitmix_mix(seed ^ splitmix_mix(stream + 0x632be59bd9b4e019ULL))) {}

    // The stream of pixel `pixel` in pass `pass` by `sampler`: eye and light subpaths of
    // that pixel and pass draw from it, whichever thread runs them.
    static Rng for_pixel(Sampler sampler, std::uint64_t seed, std::uint64_t pass, std::uint64_t pixel) {
        if (sampler == Sampler::Independent) return Rng(seed, pixel_stream(pass, pixel));
        return with_state({0, splitmix_mix(seed ^ splitmix_mix(pixel + 0x5851f42d4c957f2dULL)),
                           sobol::reverse_bits(static_cast<std::uint32_t>(pass)), Sampler::Sobol});
    }

    std::uint64_t next_u64() { return splitmix_mix(state_ += kSplitMixIncrement); }
    // Uniform in [0, 1): the top 53 bits make every double exactly representable.
    double uniform() {
        if (sampler_ == Sampler::Sobol) {
            return sobol::dimension_of<sobol::ScalarBits>(key_, mirrored_pass_, state_++);
        }
        return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
    }

    // Two numbers that make one 2-D sample together (a direction, a point on a disk
    // or a sphere), in this order: uniform() twice for independent numbers; the
    // sobol sampler takes the next whole pair of dimensions (2j, 2j + 1), skipping
    // one if need be, so that the pair is stratified as a pair.
    using Pair = sobol::PairOf<double>;
    Pair uniform2() {
        if (sampler_ == Sampler::Sobol) {
            const std::uint64_t pair = (state_ + 1) / 2;  // the next whole pair of dimensions
            state_ = 2 * pair + 2;
            return sobol::point<sobol::ScalarBits>(key_, mirrored_pass_, pair);
        }
        const double u1 = uniform();
        return {u1, uniform()};
    }

    // The light subpath's numbers: the sobol sampler gives them dimensions of their
    // own (starting from 0 with another key), so that the light subpath's first
    // numbers are stratified whatever the length of the eye subpath before it.
    void begin_light_subpath() {
        if (sampler_ == Sampler::Sobol) key_ = splitmix_mix(key_ ^ 0x2545f4914f6cdd1dULL), state_ = 0;
    }

    // The whole state, for four streams in one register (LaneRng, engine/lanes.h), and
    // a stream that continues from a state. The independent sampler's counter, or the
    // sobol sampler's next dimension, its key and its pass (the bits mirrored).
    struct State {
        std::uint64_t counter, key, mirrored_pass;
        Sampler sampler;
    };
    State state() const { return {state_, key_, mirrored_pass_, sampler_}; }
    static Rng with_state(const State& s) { return Rng(s); }
private:
    explicit Rng(const State& s) : state_(s.counter), key_(s.key), mirrored_pass_(s.mirrored_pass), sampler_(s.sampler) {}
    std::uint64_t state_;
    std::uint64_t key_ = 0, mirrored_pass_ = 0;
    Sampler sampler_ = Sampler::Independent;
};

}  // namespace edubpt
