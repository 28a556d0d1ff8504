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
    x = (x << 16) | (x >> 16);
    x = ((x & 0x00ff00ffu) << 8) | ((x & 0xff00ff00u) >> 8);
    x = ((x & 0x0f0f0f0fu) << 4) | ((x & 0xf0f0f0f0u) >> 4);
    x = ((x & 0x33333333u) << 2) | ((x & 0xccccccccu) >> 2);
    return ((x & 0x55555555u) << 1) | ((x & 0xaaaaaaaau) >> 1);
}

// Sobol's dimension 0 (van der Corput: the index's bits mirrored) and dimension 1
// (the generator matrix is Pascal's triangle mod 2), as 32-bit fractions.
inline std::uint32_t dimension0(std::uint32_t i) { return reverse_bits(i); }
inline std::uint32_t dimension1(std::uint32_t i) {
    std::uint32_t x = 0;
    for (std::uint32_t column = 1u << 31; i != 0; i >>= 1, column ^= column >> 1)
        if (i & 1) x ^= column;
    return x;
}

// A nested uniform scramble of the 32-bit fraction x: each bit is flipped or not
// by a hash of the bits above it. On the mirrored bits that is a map in which
// every bit depends only on the bits below it: adding, multiplying by an odd
// number and xoring with a multiple by an even number are such maps.
inline std::uint32_t owen_scramble(std::uint32_t x, std::uint64_t seed) {
    x = reverse_bits(x);
    x += static_cast<std::uint32_t>(seed);
    x *= static_cast<std::uint32_t>(seed >> 32) | 1u;
    x ^= x * 0x9e3779b8u;
    x ^= x * 0xbf58476cu;
    x += static_cast<std::uint32_t>(seed >> 16);
    x ^= x * 0x94d049bau;
    x ^= x * 0x7f4a7c14u;
    return reverse_bits(x);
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
        return with_state({0, mix(seed ^ mix(pixel + 0x5851f42d4c957f2dULL)), pass, Sampler::Sobol});
    }

    std::uint64_t next_u64() { return mix(state_ += kIncrement); }
    // Uniform in [0, 1): the top 53 bits make every double exactly representable.
    double uniform() {
        if (sampler_ == Sampler::Sobol) return sobol_uniform(key_, index_, state_++);
        return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
    }

    // The light subpath's numbers: the sobol sampler gives them dimensions of their
    // own (starting from 0 with another key), so that the light subpath's first
    // numbers are stratified whatever the length of the eye subpath before it.
    void begin_light_subpath() {
        if (sampler_ == Sampler::Sobol) key_ = mix(key_ ^ 0x2545f4914f6cdd1dULL), state_ = 0;
    }

    // Dimension `dimension` of pass `pass`'s point for the pixel of key `key`: the
    // pair of dimensions (2j, 2j + 1) is a shuffled, scrambled (0,2)-sequence point.
    static double sobol_uniform(std::uint64_t key, std::uint64_t pass, std::uint64_t dimension) {
        const std::uint64_t pair_key = mix(key ^ mix((dimension >> 1) + 0x632be59bd9b4e019ULL));
        const std::uint32_t index = sobol::owen_scramble(static_cast<std::uint32_t>(pass), pair_key);
        const bool second = dimension & 1;
        const std::uint32_t x = second ? sobol::dimension1(index) : sobol::dimension0(index);
        const std::uint64_t coordinate_key = mix(pair_key + 1 + (second ? 1 : 0));
        const std::uint32_t scrambled = sobol::owen_scramble(x, coordinate_key);
        // The 21 bits below the sequence's 32: random, as a full scramble makes them.
        return static_cast<double>((std::uint64_t(scrambled) << 21) | (coordinate_key >> 43)) * 0x1.0p-53;
    }

    // The whole state, for four streams in one register (LaneRng, engine/lanes.h), and
    // a stream that continues from a state. The independent sampler's counter, or the
    // sobol sampler's next dimension, its key and its pass.
    struct State {
        std::uint64_t counter, key, pass;
        Sampler sampler;
    };
    State state() const { return {state_, key_, index_, sampler_}; }
    static Rng with_state(const State& s) { return Rng(s); }
    static constexpr std::uint64_t kIncrement = 0x9e3779b97f4a7c15ULL;

    static std::uint64_t mix(std::uint64_t z) {
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }

private:
    explicit Rng(const State& s) : state_(s.counter), key_(s.key), index_(s.pass), sampler_(s.sampler) {}
    std::uint64_t state_;
    std::uint64_t key_ = 0, index_ = 0;
    Sampler sampler_ = Sampler::Independent;
};

}  // namespace edubpt
