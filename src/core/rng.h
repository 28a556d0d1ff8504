// Reproducible random numbers. Every pixel and pass gets its own stream,
// derived from (seed, stream id), so an image does not depend on how many
// threads rendered it. Two samplers make them (chapter 10, "Stratified samples"):
// independent numbers (the lecture's) and a stratified low-discrepancy sequence.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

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

// The scrambled (0,2)-sequence (Owen 1995; Burley 2020, "Practical hash-based Owen
// scrambling"): Sobol's first two dimensions, each point's index shuffled and each
// coordinate scrambled by a nested uniform scramble, seeded per pixel and dimension.
namespace sobol {

inline std::uint32_t reverse_bits(std::uint32_t x) {
    x = __builtin_bswap32(x);
    x = ((x & 0x0f0f0f0fu) << 4) | ((x & 0xf0f0f0f0u) >> 4);
    x = ((x & 0x33333333u) << 2) | ((x & 0xccccccccu) >> 2);
    return ((x & 0x55555555u) << 1) | ((x & 0xaaaaaaaau) >> 1);
}

// Sobol's dimension 1, whose generator matrix is Pascal's triangle mod 2: column j
// (index bit j) is c_j, c_0 = 2^31, c_(j+1) = c_j xor (c_j >> 1); dimension 0 is van
// der Corput's, column j = 2^(31 - j): the index's bits mirrored. Both are kept
// mirrored here (bit 31 - k of the fraction at bit k), the form the scramble works
// on: dimension 0 is then the index itself, dimension 1 the sum of the mirrored
// columns of the index's bits, a byte at a time from tables of every byte's sum.
struct ByteColumns {
    std::uint32_t sum[4][256];
};
constexpr ByteColumns mirrored_dimension1_tables() {
    ByteColumns t{};
    std::uint32_t column = 1u << 31, mirrored[32] = {};
    for (int j = 0; j < 32; ++j, column ^= column >> 1)
        for (int k = 0; k < 32; ++k)
            if (column & (1u << k)) mirrored[j] |= 1u << (31 - k);
    for (int b = 0; b < 4; ++b)
        for (int byte = 0; byte < 256; ++byte)
            for (int k = 0; k < 8; ++k)
                if (byte & (1 << k)) t.sum[b][byte] ^= mirrored[8 * b + k];
    return t;
}
inline constexpr ByteColumns kMirroredDimension1 = mirrored_dimension1_tables();
inline std::uint32_t mirrored_dimension1(std::uint32_t i) {
    const auto& t = kMirroredDimension1.sum;
    return t[0][i & 255] ^ t[1][(i >> 8) & 255] ^ t[2][(i >> 16) & 255] ^ t[3][i >> 24];
}

// A nested uniform scramble (Owen's), on mirrored bits: each bit of the fraction is
// flipped or not by a hash of the bits above it, so on the mirrored bits every bit
// depends only on the bits below it. Adding, multiplying by an odd number and
// xoring with a multiple by an even number are such maps.
inline std::uint32_t mirrored_owen_scramble(std::uint32_t x, std::uint32_t seed) {
    x += seed;
    x *= (seed >> 1) | 1u;
    x ^= x * 0x9e3779b8u;
    x += seed * 0x94d049bbu;
    x ^= x * 0xbf58476cu;
    x ^= x * 0x7f4a7c14u;
    return x;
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
        : state_(mix(seed ^ mix(stream + 0x632be59bd9b4e019ULL))) {}

    // The stream of pixel `pixel` in pass `pass` by `sampler`: eye and light subpaths of
    // that pixel and pass draw from it, whichever thread runs them.
    static Rng for_pixel(Sampler sampler, std::uint64_t seed, std::uint64_t pass, std::uint64_t pixel) {
        if (sampler == Sampler::Independent) return Rng(seed, pixel_stream(pass, pixel));
        return with_state({0, mix(seed ^ mix(pixel + 0x5851f42d4c957f2dULL)),
                           sobol::reverse_bits(static_cast<std::uint32_t>(pass)), Sampler::Sobol});
    }

    std::uint64_t next_u64() { return mix(state_ += kIncrement); }
    // Uniform in [0, 1): the top 53 bits make every double exactly representable.
    double uniform() {
        if (sampler_ == Sampler::Sobol) return sobol_uniform(key_, mirrored_pass_, state_++);
        return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
    }

    // The light subpath's numbers: the sobol sampler gives them dimensions of their
    // own (starting from 0 with another key), so that the light subpath's first
    // numbers are stratified whatever the length of the eye subpath before it.
    void begin_light_subpath() {
        if (sampler_ == Sampler::Sobol) key_ = mix(key_ ^ 0x2545f4914f6cdd1dULL), state_ = 0;
    }

    // Dimension `dimension` of a pass's point for the pixel of key `key`, the pass's
    // bits mirrored in `mirrored_pass`: the pair of dimensions (2j, 2j + 1) is a
    // shuffled, scrambled (0,2)-sequence point.
    static double sobol_uniform(std::uint64_t key, std::uint64_t mirrored_pass, std::uint64_t dimension) {
        // The pair's hash: its low half shuffles the index (an Owen scramble of its
        // mirrored bits: passes 0 .. 2^m - 1 stay a block of 2^m consecutive points),
        // its high half, and that of an odd multiple, seed the two coordinates' scrambles.
        const std::uint64_t pair = mix(key + (dimension >> 1) * kIncrement);
        const std::uint64_t other = pair * 0xd6e8feb86659fd93ULL;
        const std::uint32_t index = sobol::reverse_bits(sobol::mirrored_owen_scramble(
            static_cast<std::uint32_t>(mirrored_pass), static_cast<std::uint32_t>(pair)));
        const bool second = dimension & 1;
        const std::uint32_t x = second ? sobol::mirrored_dimension1(index) : index;  // mirrored
        const std::uint32_t scrambled = sobol::reverse_bits(
            sobol::mirrored_owen_scramble(x, static_cast<std::uint32_t>((second ? other : pair) >> 32)));
        // The 21 bits below the sequence's 32: random, as a full scramble makes them.
        return static_cast<double>((std::uint64_t(scrambled) << 21) | ((other >> (second ? 0 : 21)) & 0x1fffff)) *
               0x1.0p-53;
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
    static constexpr std::uint64_t kIncrement = 0x9e3779b97f4a7c15ULL;

    static std::uint64_t mix(std::uint64_t z) {
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }

private:
    explicit Rng(const State& s) : state_(s.counter), key_(s.key), mirrored_pass_(s.mirrored_pass), sampler_(s.sampler) {}
    std::uint64_t state_;
    std::uint64_t key_ = 0, mirrored_pass_ = 0;
    Sampler sampler_ = Sampler::Independent;
};

}  // namespace edubpt
