// Reproducible random numbers. Every pixel and pass gets its own stream,
// derived from (seed, stream id), so an image does not depend on how many
// threads rendered it.
#pragma once
#include <cstdint>

namespace edubpt {

// SplitMix64 (Steele, Lea, Flood 2014): a 64-bit counter passed through a
// strong mixing function. Small, fast, and good enough for Monte Carlo.
class Rng {
public:
    explicit Rng(std::uint64_t seed, std::uint64_t stream = 0)
        : state_(mix(seed ^ mix(stream + 0x632be59bd9b4e019ULL))) {}

    std::uint64_t next_u64() { return mix(state_ += kIncrement); }
    // Uniform in [0, 1): the top 53 bits make every double exactly representable.
    double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

    // The counter, for four streams in one register (LaneRng, engine/lanes.h), and a
    // stream that continues from a counter.
    std::uint64_t state() const { return state_; }
    static Rng with_state(std::uint64_t state) { return Rng(FromState{}, state); }
    static constexpr std::uint64_t kIncrement = 0x9e3779b97f4a7c15ULL;

    static std::uint64_t mix(std::uint64_t z) {
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }

private:
    struct FromState {};
    Rng(FromState, std::uint64_t state) : state_(state) {}
    std::uint64_t state_;
};

// The stream of pixel `pixel` in pass `pass`: eye and light subpaths of that
// pixel and pass draw from it, whichever thread runs them.
inline std::uint64_t pixel_stream(std::uint64_t pass, std::uint64_t pixel) {
    return (pass << 32) ^ pixel;
}

}  // namespace edubpt
