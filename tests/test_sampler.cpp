// The samplers of core/rng.h (chapter 10, "Stratified samples"): the sobol
// sampler's points are stratified over a pixel's passes and uniform across
// pixels and dimensions (chi-square, src/probability/chi2.h); renders with it
// are unbiased (the white furnace's closed form, and the independent sampler's
// images); they are reproducible by seed and do not depend on the thread count.
#include <doctest/doctest.h>

#include <set>

#include "app/algorithms.h"
#include "core/scene_file.h"
#include "probability/chi2.h"
#include "support/camera_quadrature.h"
#include "support/image_compare.h"
#include "support/test_scenes.h"

using namespace edubpt;
using namespace edubpt::testing;

namespace {

// Chi-square tests in this program (Sidak's m): three pairs of dimensions across
// pixels, three pairs from different pads within a pixel, the light subpath's pair.
constexpr int kTests = 7;
chi2::Settings settings(std::size_t samples) {
    return {.tests_in_program = kTests, .alpha = 0.01, .samples = samples};
}
const chi2::Rectangle kUnitSquare{.x0 = 0, .x1 = 1, .y0 = 0, .y1 = 1, .cells_u = 16, .cells_v = 16};

// Numbers `first` and `second` (draw order) of pixel `pixel`'s stream in pass `pass`,
// as a point of the unit square.
Vec3 draws(std::uint64_t seed, std::uint64_t pass, std::uint64_t pixel, int first, int second,
           bool light = false) {
    Rng rng = Rng::for_pixel(Sampler::Sobol, seed, pass, pixel);
    if (light) rng.begin_light_subpath();
    double u = 0, v = 0;
    for (int d = 0; d <= std::max(first, second); ++d) {
        const double x = rng.uniform();
        if (d == first) u = x;
        if (d == second) v = x;
    }
    return {u, v, 0};
}

// The image's mean over `batches` independent renders (seeds seed, seed + 1, ...).
Batches batches_of(const char* algo, const Scene& scene, int batches, int passes, std::uint64_t seed,
                   Sampler sampler) {
    const Camera camera(scene.camera);
    std::uint64_t rejected = 0;
    Batches b = render_batches(camera.width(), camera.height(), make_estimator(algo, scene, camera), batches,
                               passes, seed, &rejected, sampler);
    CHECK(rejected == 0);
    return b;
}

}  // namespace

TEST_CASE("the sobol sampler stratifies each pair of dimensions over a pixel's passes") {
    // Passes 0 .. 2^m - 1 of a pixel, in dimensions (2j, 2j + 1), are a (0, m, 2)-net:
    // every box [a 2^-i, (a + 1) 2^-i) x [b 2^-(m-i), (b + 1) 2^-(m-i)) holds one point.
    const int m = 8, n = 1 << m;
    for (std::uint64_t pixel : {0ull, 12345ull})
        for (int pair : {0, 1, 3, 9}) {
            std::vector<Vec3> points;
            for (int pass = 0; pass < n; ++pass) points.push_back(draws(3, pass, pixel, 2 * pair, 2 * pair + 1));
            int bad_shapes = 0;
            for (int i = 0; i <= m; ++i) {
                std::set<std::pair<int, int>> boxes;
                for (const Vec3& p : points) boxes.insert({int(p.x * (1 << i)), int(p.y * (1 << (m - i)))});
                bad_shapes += int(boxes.size()) != n;
            }
            CAPTURE(pixel);
            CAPTURE(pair);
            CHECK(bad_shapes == 0);
        }
}

TEST_CASE("the sobol sampler's points are uniform across pixels and across pairs of dimensions") {
    // One pass's points over many pixels: each pixel's scramble is its own.
    for (const auto& [first, second, pass] : {std::tuple{0, 1, 0}, std::tuple{2, 3, 5}, std::tuple{5, 6, 77}}) {
        std::uint64_t pixel = 0;
        Rng unused(0);
        const auto r = chi2::test_continuous(
            "dimensions " + std::to_string(first) + ", " + std::to_string(second) + " across pixels", kUnitSquare,
            [&](Rng&) { return draws(9, pass, pixel++, first, second); }, [](const Vec3&) { return 1.0; }, unused,
            settings(200000));
        MESSAGE(r.message);
        CHECK(r.passed);
    }
    // Dimensions of two pads of one pixel over its passes: the shuffled indices make
    // them independent (without the shuffle, both pads would share their strata).
    for (const auto& [first, second] : {std::pair{0, 2}, std::pair{1, 3}, std::pair{0, 7}}) {
        std::uint64_t pass = 0;
        Rng unused(0);
        const auto r = chi2::test_continuous(
            "dimensions " + std::to_string(first) + ", " + std::to_string(second) + " over a pixel's passes",
            kUnitSquare, [&](Rng&) { return draws(9, pass++, 4242, first, second); },
            [](const Vec3&) { return 1.0; }, unused, settings(1 << 16));
        MESSAGE(r.message);
        CHECK(r.passed);
    }
    // The light subpath's dimensions (Rng::begin_light_subpath).
    std::uint64_t pixel = 0;
    Rng unused(0);
    const auto r = chi2::test_continuous(
        "the light subpath's dimensions 0, 1 across pixels", kUnitSquare,
        [&](Rng&) { return draws(9, 3, pixel++, 0, 1, true); }, [](const Vec3&) { return 1.0; }, unused,
        settings(200000));
    MESSAGE(r.message);
    CHECK(r.passed);
}

TEST_CASE("a sobol number drawn alone is its pair's coordinate, and the bit reversal mirrors every bit") {
    // The reversal by its definition, bit k to bit 31 - k: the sampler's (two
    // instructions with GFNI, shifts and masks without) must agree on every value tried.
    auto mirrored = [](std::uint32_t x) {
        std::uint32_t r = 0;
        for (int k = 0; k < 32; ++k) r |= ((x >> k) & 1u) << (31 - k);
        return r;
    };
    int wrong = 0;
    for (std::uint64_t i = 0; i < 100000; ++i) {
        const auto x = static_cast<std::uint32_t>(splitmix_mix(i));
        wrong += sobol::ScalarBits::reverse(x) != mirrored(x) || sobol::reverse_bits(x) != mirrored(x);
    }
    for (std::uint32_t x : {0u, 1u, 0x80000000u, 0xffffffffu, 0x0f0f0f0fu})
        wrong += sobol::ScalarBits::reverse(x) != mirrored(x);
    CHECK(wrong == 0);
    // dimension_of(d) is coordinate d % 2 of point(d / 2), bit for bit.
    int differ = 0;
    for (std::uint64_t key = 0; key < 64; ++key)
        for (std::uint64_t pass = 0; pass < 16; ++pass)
            for (std::uint64_t d = 0; d < 12; ++d) {
                const std::uint64_t k = splitmix_mix(key), m = sobol::reverse_bits(static_cast<std::uint32_t>(pass));
                const auto pair = sobol::point<sobol::ScalarBits>(k, m, d / 2);
                differ += sobol::dimension_of<sobol::ScalarBits>(k, m, d) != (d % 2 ? pair.u2 : pair.u1);
            }
    CHECK(differ == 0);
}

TEST_CASE("uniform2 draws a whole pair of dimensions, and two numbers in order for independent numbers") {
    // Sobol: after an odd number of draws the pair skips one dimension, so that its two
    // numbers are dimensions (2j, 2j + 1) of one point, which uniform() also draws.
    for (int before = 0; before < 5; ++before) {
        Rng pair = Rng::for_pixel(Sampler::Sobol, 3, 5, 11), single = pair;
        for (int i = 0; i < before; ++i) pair.uniform();
        const Rng::Pair p = pair.uniform2();
        const int first = before + before % 2;  // the next even dimension
        for (int d = 0; d < first; ++d) single.uniform();
        CHECK(p.u1 == single.uniform());
        CHECK(p.u2 == single.uniform());
        const double next = pair.uniform();  // both go on from dimension first + 2
        CHECK(next == single.uniform());
    }
    Rng pair = Rng::for_pixel(Sampler::Independent, 3, 5, 11), single = pair;
    pair.uniform();
    single.uniform();
    const Rng::Pair p = pair.uniform2();
    CHECK(p.u1 == single.uniform());
    CHECK(p.u2 == single.uniform());
}

TEST_CASE("the light subpath's numbers are not the eye subpath's") {
    Rng eye = Rng::for_pixel(Sampler::Sobol, 1, 0, 7), light = eye;
    light.begin_light_subpath();
    int same = 0;
    for (int d = 0; d < 64; ++d) same += eye.uniform() == light.uniform();
    CHECK(same == 0);
}

namespace {

// The furnace of furnace_scene (support/test_scenes.h): `algo` with the sobol sampler,
// 16 independent renders (seeds) of `passes` passes giving the image mean's variance.
void check_furnace(const char* algo, int passes, double sharpness = 0.05) {
    const Scene s = furnace_scene(5.0, false);
    const Camera camera(s.camera);
    double expected = 0;
    for (int y = 0; y < camera.height(); ++y)
        for (int x = 0; x < camera.width(); ++x) expected += uniform_radiance_response(camera, x, y);
    expected /= camera.pixel_count();  // Le / (1 - rho) = 1
    const Batches b = batches_of(algo, s, 16, passes, 21, Sampler::Sobol);
    const RegionEstimate e = region_estimate(b, 0, 0, camera.width(), camera.height(), 1);
    CAPTURE(std::string(algo));
    CAPTURE(e.mean);
    CAPTURE(expected);
    CAPTURE(std::sqrt(e.variance));
    CHECK(std::abs(e.mean - expected) < 4.5 * std::sqrt(e.variance));
    CHECK(std::sqrt(e.variance) < sharpness * expected);  // 0.05: sharp enough to see a 20 % error
}

}  // namespace

TEST_CASE("with the sobol sampler, the path tracer, the BDPT and lt-connect see the white furnace's Le / (1 - rho)") {
    check_furnace("pt", 8);
    check_furnace("bdpt", 4);
    check_furnace("lt-connect", 8);
}

TEST_CASE("with the sobol sampler, the light tracer sees the white furnace's Le / (1 - rho)" *
          doctest::test_suite("slow")) {
    check_furnace("lt", 256, 0.08);  // the lens is hit rarely
}

TEST_CASE("with the sobol sampler, the Cornell box's images agree with the independent sampler's") {
    // Block by block, 16 renders of each (other seeds), with both variances.
    const Scene scene = small_scene("scenes/cornell.toml", 32, 24);
    for (const auto& [algo, passes] : {std::pair{"pt", 16}, std::pair{"bdpt", 4}}) {
        const Comparison c = compare_images(batches_of(algo, scene, 16, passes, 100, Sampler::Sobol),
                                            batches_of(algo, scene, 16, passes, 200, Sampler::Independent), 8, 8);
        CAPTURE(std::string(algo));
        INFO(describe(c));
        CHECK(agree(c));
    }
}

TEST_CASE("with the sobol sampler, the same seed gives the same image whatever the thread count") {
    const Scene scene = small_scene("scenes/cornell.toml", 24, 16);
    const Camera camera(scene.camera);
    for (const char* algo : {"pt", "bdpt", "lt-connect"}) {
        auto render = [&](int threads, std::uint64_t seed, Sampler sampler) {
            RenderOptions options;
            options.passes = 4;
            options.threads = threads;
            options.seed = seed;
            options.sampler = sampler;
            return render_passes(24, 16, options, make_estimator(algo, scene, camera)).film.mean();
        };
        const Image one = render(1, 5, Sampler::Sobol);
        CAPTURE(std::string(algo));
        CHECK(std::count_if(one.pixels.begin(), one.pixels.end(), [](const Vec3& v) { return !is_black(v); }) > 20);
        CHECK(one.pixels == render(2, 5, Sampler::Sobol).pixels);
        CHECK(one.pixels == render(3, 5, Sampler::Sobol).pixels);
        CHECK(one.pixels != render(2, 6, Sampler::Sobol).pixels);
        CHECK(one.pixels != render(2, 5, Sampler::Independent).pixels);
    }
}
