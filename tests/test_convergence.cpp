// Chapter "results": the convergence report's numbers. The reference-noise
// correction against a synthetic case whose answer is known; the error of
// unbiased algorithms falling as 1/sqrt(samples) in a real report; a hard
// maximum path length levelling off above the reference's noise, and saying so.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "convergence/converge_command.h"
#include "convergence/convergence.h"
#include "core/scene_file.h"

using namespace edubpt;

namespace {

// Rows of a CSV file as maps column -> text (no quoted commas in the columns read here).
std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    std::stringstream hs(line);
    for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
    std::vector<std::map<std::string, std::string>> rows;
    while (std::getline(in, line)) {
        std::map<std::string, std::string> row;
        std::stringstream ls(line);
        std::string cell;
        for (std::size_t i = 0; i < header.size() && std::getline(ls, cell, ','); ++i) row[header[i]] = cell;
        rows.push_back(row);
    }
    return rows;
}

// The synthetic case: truth T, a reference R = T + noise of known variance, an image
// I = T + bias + noise. Returns (metrics, the expected values).
struct Synthetic {
    Image truth, reference, reference_variance, image, image_variance;
};
Synthetic make_synthetic(double rel_bias, double rel_noise_i, double rel_noise_r, std::uint32_t seed) {
    constexpr int W = 128, H = 128;
    Synthetic s{Image(W, H), Image(W, H), Image(W, H), Image(W, H), Image(W, H)};
    std::mt19937_64 gen(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            for (int c = 0; c < 3; ++c) {
                const double t = 0.5 + 1.5 * x / W + 0.2 * c + 0.3 * y / H;  // 0.5 .. 2.4
                s.truth.at(x, y)[c] = t;
                s.reference.at(x, y)[c] = t + rel_noise_r * t * normal(gen);
                s.reference_variance.at(x, y)[c] = rel_noise_r * t * rel_noise_r * t;
                s.image.at(x, y)[c] = t + rel_bias * t + rel_noise_i * t * normal(gen);
                s.image_variance.at(x, y)[c] = rel_noise_i * t * rel_noise_i * t;
            }
    return s;
}

// eps Rbar^2 of the relative error for a reference image.
double rel_eps(const Image& reference) {
    double sum = 0;
    for (const Vec3& p : reference.pixels) sum += p.x + p.y + p.z;
    const double mean = sum / (3.0 * reference.pixels.size());
    return kRelMseEpsilon * mean * mean;
}

// mean over pixels and channels of f(T) for the synthetic truth.
template <class F>
double mean_over(const Image& truth, F f) {
    double sum = 0;
    for (const Vec3& p : truth.pixels)
        for (int c = 0; c < 3; ++c) sum += f(p[c]);
    return sum / (3.0 * truth.pixels.size());
}

}  // namespace

TEST_CASE("reference-noise correction: a synthetic case with a known answer") {
    const double b = 0.02, si = 0.03, sr = 0.02;  // relative bias, image noise, reference noise
    const Synthetic s = make_synthetic(b, si, sr, 7);
    const ErrorMetrics m = measure_error(s.image, s.image_variance, s.reference, s.reference_variance);
    const double eps = rel_eps(s.reference);

    // Expected, from the truth: E[(I - T)^2] = (b^2 + si^2) T^2 for every pixel.
    const double mse = mean_over(s.truth, [&](double t) { return (b * b + si * si) * t * t; });
    const double rel = mean_over(s.truth, [&](double t) { return (b * b + si * si) * t * t / (t * t + eps); });
    const double bias2 = mean_over(s.truth, [&](double t) { return b * b * t * t / (t * t + eps); });
    const double var_r = mean_over(s.truth, [&](double t) { return sr * sr * t * t; });
    // The standard error of a mean of N terms (I - R)^2 with I - R ~ N(mu, sigma^2):
    // Var = 2 sigma^4 + 4 mu^2 sigma^2, sigma^2 = (si^2 + sr^2) T^2 (upper bound at T = 2.4).
    const double t_max = 2.4, sigma2 = (si * si + sr * sr) * t_max * t_max, mu = b * t_max;
    const double se = std::sqrt((2 * sigma2 * sigma2 + 4 * mu * mu * sigma2) / (3.0 * 128 * 128));
    CAPTURE(m.rmse);
    CAPTURE(mse);
    CAPTURE(se);
    // Corrected: the error against the truth, within 4 standard errors.
    CHECK(std::abs(m.rmse * m.rmse - mse) < 4 * se);
    // Uncorrected: too large by the reference's variance, which hides how good the image is.
    CHECK(std::abs(m.rmse_raw * m.rmse_raw - (mse + var_r)) < 4 * se);
    CHECK(m.rmse_raw * m.rmse_raw - mse > 10 * se);  // the test can tell the two apart
    // relMSE: T^2 / (R^2 + eps) differs from T^2 / (T^2 + eps) by O(sr^2) = 0.04 % (eps = 0.01 Rbar^2).
    CAPTURE(m.rel_mse);
    CAPTURE(rel);
    CHECK(std::abs(m.rel_mse - rel) < 0.03 * rel);
    CHECK(m.rel_mse_raw > 1.2 * rel);
    // The image's own variance is known too: what is left is the bias^2.
    // (The relative measures divide by R^2 + eps, R the reference as measured.)
    auto over_reference = [&](double rel_var) {
        double sum = 0;
        for (std::size_t i = 0; i < s.truth.pixels.size(); ++i)
            for (int c = 0; c < 3; ++c) {
                const double t = s.truth.pixels[i][c], r = s.reference.pixels[i][c];
                sum += rel_var * t * t / (r * r + eps);
            }
        return sum / (3.0 * s.truth.pixels.size());
    };
    CHECK(m.own_rel_var == doctest::Approx(over_reference(si * si)).epsilon(1e-9));
    CHECK(std::abs(m.excess - bias2) < 4 * m.excess_std_error + 0.01 * bias2);
    CHECK(m.excess / m.excess_std_error > 5);
    CHECK(m.reference_floor == doctest::Approx(over_reference(sr * sr)).epsilon(1e-9));

    SUBCASE("no bias: the excess is zero within its standard error") {
        const Synthetic u = make_synthetic(0.0, si, sr, 8);
        const ErrorMetrics e = measure_error(u.image, u.image_variance, u.reference, u.reference_variance);
        const double eps_u = rel_eps(u.reference);
        CAPTURE(e.excess);
        CAPTURE(e.excess_std_error);
        CHECK(std::abs(e.excess) < 4 * e.excess_std_error);
        CHECK(std::abs(e.rel_mse - mean_over(u.truth, [&](double t) {
                  return si * si * t * t / (t * t + eps_u);
              })) < 0.03 * e.rel_mse);
    }
    SUBCASE("a noise-free reference needs no correction") {
        const ErrorMetrics e = measure_error(s.image, s.image_variance, s.truth, Image());
        CHECK(e.reference_floor == 0);
        CHECK(e.rmse == doctest::Approx(e.rmse_raw));
        CHECK(std::abs(e.rmse * e.rmse - mse) < 4 * se);
    }
    CHECK_THROWS_AS(measure_error(Image(4, 4), Image(), Image(5, 4), Image()), std::invalid_argument);
}

TEST_CASE("the per-pixel relative error (the viewer's map) is what the uncorrected relMSE averages") {
    const Synthetic s = make_synthetic(0.02, 0.03, 0.02, 9);
    CHECK(rel_mse_offset(s.reference) == doctest::Approx(rel_eps(s.reference)).epsilon(1e-12));
    const Image map = relative_error_map(s.image, s.reference);
    REQUIRE(map.width == s.image.width);
    REQUIRE(map.height == s.image.height);
    const double eps = rel_eps(s.reference);
    double sum = 0, worst = 0;
    for (std::size_t i = 0; i < map.pixels.size(); ++i) {
        double e = 0;
        for (int c = 0; c < 3; ++c) {
            const double d = s.image.pixels[i][c] - s.reference.pixels[i][c], r = s.reference.pixels[i][c];
            e += d * d / (r * r + eps) / 3;
        }
        worst = std::max(worst, std::abs(map.pixels[i].x - e) / e);
        sum += map.pixels[i].x;
    }
    CHECK(worst < 1e-12);
    const ErrorMetrics m = measure_error(s.image, Image(), s.reference, Image());
    CHECK(sum / double(map.pixels.size()) == doctest::Approx(m.rel_mse_raw).epsilon(1e-12));
    CHECK(m.rel_mse == m.rel_mse_raw);  // no variances, nothing taken out
}

TEST_CASE("the report: unbiased errors fall with slope -1/2, a path-length cut of 2 levels off" * doctest::test_suite("slow")) {
    // A real report, small: the Cornell box at 40x30, runs of 256 passes scored at
    // log-spaced pass counts (deterministic), against a path-traced reference of
    // 1024 passes with another seed. The slope is fitted against passes (samples
    // per pixel), which are proportional to time and do not depend on the machine.
    ConvergeArgs a;
    a.scene = "scenes/cornell.toml";
    a.algos = "pt,bdpt";
    a.spp = 256;
    a.reference_algo = "bdpt";
    a.reference_spp = 512;
    a.resolution = "40x30";
    a.threads = 1;  // tiny images: one thread is faster than two on a shared machine
    a.out = std::string(EDUBPT_BINARY_DIR) + "/test-output/convergence";
    a.no_plot = true;
    a.quiet = true;
    const ConvergeReport report = run_converge(a);

    // The cut, against the same reference (given with --reference this time), for
    // longer: it is cheap, and the levelling off shows once its variance is small.
    ConvergeArgs b = a;
    b.algos = "pt:max_path_length=2";
    b.spp = 2048;
    b.reference = a.out + "/reference.exr";
    b.out = a.out + "-cut";
    const ConvergeReport cut_report = run_converge(b);

    std::map<std::string, std::vector<double>> spp, rmse, rel, floor;
    for (const auto* r : {&report, &cut_report})
        for (const auto& row : read_csv(r->csv)) {
            const std::string& run = row.at("algorithm");
            spp[run].push_back(std::stod(row.at("spp")));
            rmse[run].push_back(std::stod(row.at("rmse")));
            rel[run].push_back(std::stod(row.at("rel_mse")));
            floor[run].push_back(std::stod(row.at("reference_floor")));
        }
    REQUIRE(spp.size() == 3);
    for (const char* run : {"pt", "bdpt"}) {
        CAPTURE(run);
        REQUIRE(spp[run].size() >= 10);
        CHECK(spp[run].front() == 1);
        CHECK(spp[run].back() == 256);
        const double slope = log_log_slope(spp[run], rmse[run]);
        CAPTURE(slope);
        CHECK(std::abs(slope + 0.5) < 0.1);
    }
    std::map<std::string, std::map<std::string, std::string>> summary;
    for (const auto* r : {&report, &cut_report})
        for (const auto& row : read_csv(r->summary_csv)) summary[row.at("algorithm")] = row;
    CHECK(summary.at("pt").at("biased") == "unbiased");
    CHECK(summary.at("bdpt").at("biased") == "unbiased");

    // The cut: over the last decade of passes the relMSE hardly falls any more, and it
    // stays far above the reference's noise floor (which is subtracted anyway) and
    // above the unbiased path tracer's error at an eighth of the passes.
    const auto& cut = "pt:max_path_length=2";
    const double late_slope = log_log_slope(spp[cut], rel[cut], 204.8);
    CAPTURE(late_slope);
    CAPTURE(rel[cut].back());
    CHECK(late_slope > -0.25);
    CHECK(rel[cut].back() > 10 * floor[cut].back());
    CHECK(rel[cut].back() > rel["pt"].back());
    CHECK(summary.at(cut).at("biased") == "biased");
    CHECK(summary.at(cut).at("biased_by_settings") == "yes");
    CHECK(summary.at(cut).at("verdict").find("levels off") != std::string::npos);
    CHECK(summary.at(cut).at("seconds_to_1e-3").empty());
}

TEST_CASE("run specs and studies") {
    const RunSpec r = parse_run_spec("pt:rr=off:max_path_length=8");
    CHECK(r.algorithm == "pt");
    CHECK(r.russian_roulette == false);
    CHECK(r.max_path_length == 8);
    CHECK(parse_run_spec("bdpt:heuristic=balance").heuristic == "balance");
    CHECK(parse_run_spec("pt:lens=pinhole").lens_radius == 0.0);
    CHECK_THROWS_AS(parse_run_spec("pt:max_path_length=x"), std::invalid_argument);
    CHECK_THROWS_AS(parse_run_spec("pt:colour=red"), std::invalid_argument);
    CHECK_THROWS_AS(parse_run_spec("bdpt:heuristic=best"), std::invalid_argument);
    const Scene base = load_scene("scenes/cornell.toml");
    CHECK_THROWS_AS(apply_run_spec(base, parse_run_spec("pt:rr=off")), std::invalid_argument);
    CHECK(reference_key(base, parse_run_spec("pt:lens=pinhole")) == "pinhole");
    CHECK(reference_key(base, parse_run_spec("pt:max_path_length=3")).empty());
    CHECK(biased_by_construction(base, parse_run_spec("pt:max_path_length=3")));
    CHECK_FALSE(biased_by_construction(base, parse_run_spec("bdpt")));
    auto all = [](const std::string&) { return true; };
    for (const auto& name : study_names()) CHECK_FALSE(make_study(name, all).runs.empty());
    CHECK_THROWS_AS(make_study("colour", all), std::invalid_argument);
}

TEST_CASE("crop regions come from the scene: the small-light scene has no mirror ball") {
    const Scene cornell = load_scene("scenes/cornell.toml");
    const Scene small = load_scene("scenes/small-light-glass.toml");
    auto names = [](const std::vector<CropRegion>& rs) {
        std::string s;
        for (const auto& r : rs) s += r.name + " ";
        return s;
    };
    const auto c = crop_regions(cornell), s = crop_regions(small);
    CHECK(names(c) == "caustic mirror light ");
    CHECK(names(s) == "caustic light ");
    for (const auto& r : c) {
        CHECK(r.x >= 0);
        CHECK(r.y >= 0);
        CHECK(r.x + r.width <= cornell.camera.width);
        CHECK(r.y + r.height <= cornell.camera.height);
    }
    // The image reads as seen from the camera: the mirror ball (x = 19, near the red
    // wall) on the left half, the glass ball's caustic (x ~ 85) on the right half,
    // the light at the top.
    CHECK(c[1].x + c[1].width / 2 < cornell.camera.width / 2);
    CHECK(c[0].x + c[0].width / 2 > cornell.camera.width / 2);
    CHECK(c[2].y + c[2].height / 2 < cornell.camera.height / 3);
    // small-light-glass: the caustic is straight below the light, on the floor.
    CHECK(std::abs(s[0].x + s[0].width / 2 - small.camera.width / 2) <= 2);
    CHECK(s[0].y > small.camera.height / 2);
}

TEST_CASE("bare ray rates: random rays and random segments through the scene, positive rates") {
    Scene s = load_scene("scenes/cornell.toml");
    s.prepare();
    const double rays = bare_ray_rate(s, 2, 0.2), shadow_rays = bare_shadow_ray_rate(s, 2, 0.2);
    CAPTURE(rays);
    CAPTURE(shadow_rays);
    CHECK(rays > 1e5);
    CHECK(shadow_rays > 1e5);
}
