// Chapter "results": the convergence report's numbers. The reference-noise
// correction against a synthetic case whose answer is known; the error of
// unbiased algorithms falling as 1/sqrt(samples) in a real report; a hard
// maximum path length levelling off above the reference's noise, and saying so.
// Then `edubpt converge`'s steps one by one (plan, files, the reference's side-car,
// the flags), without long renders.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "convergence/converge_command.h"
#include "convergence/converge_steps.h"
#include "convergence/convergence.h"
#include "core/input_error.h"
#include "core/render_rules.h"
#include "core/scene_file.h"
#include "support/process.h"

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

// The arguments of a small report on the Cornell box: pt and bdpt, 16 passes at 8x6,
// no plots, quiet.
ConvergeArgs small_converge(const std::string& out) {
    ConvergeArgs a;
    a.scene = "scenes/cornell.toml";
    a.algos = "pt,bdpt";
    a.spp = 16;
    a.resolution = "8x6";
    a.threads = 1;  // tiny images: one thread is faster than two on a shared machine
    a.out = out;
    a.no_plot = true;
    a.quiet = true;
    return a;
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
    ConvergeArgs a = small_converge(std::string(EDUBPT_BINARY_DIR) + "/test-output/convergence");
    a.spp = 256;
    a.reference_algo = "bdpt";
    a.reference_spp = 512;
    a.resolution = "40x30";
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

namespace {

namespace fs = std::filesystem;

// An empty directory of this test program's own.
fs::path fresh_dir(const std::string& name) {
    const fs::path dir = fs::path(EDUBPT_BINARY_DIR) / "test-output" / name;
    fs::remove_all(dir);
    return dir;
}

// The message `f` throws as InputError ("" if it does not).
template <class F>
std::string input_error_of(F&& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

// A result of two checkpoints, as a run of `spp` passes would leave it.
ConvergenceResult fabricated_result(double rel_mse, std::int64_t spp) {
    ConvergenceResult r;
    for (std::int64_t n : {spp / 2, spp}) {
        Checkpoint c;
        c.seconds = 0.01 * double(n);
        c.spp = n;
        c.error.rel_mse = rel_mse * double(spp) / double(n);
        c.error.rmse = std::sqrt(c.error.rel_mse);
        c.error.own_rel_var = c.error.rel_mse;
        c.error.excess_std_error = 0.1 * c.error.rel_mse;
        r.checkpoints.push_back(c);
    }
    r.seconds = 0.01 * double(spp);
    r.counters.samples = 1000;
    r.counters.rays = 3000;
    return r;
}

}  // namespace

TEST_CASE("converge's plan: the studies, each run once, the budgets and seeds; nothing written") {
    const fs::path out = fresh_dir("converge-plan");
    ConvergeArgs a = small_converge(out.string());
    a.studies = {"lens", "algorithms"};  // "algorithms" is --algos' study
    a.seed = "7";
    const ConvergePlan plan = plan_converge(a);
    CHECK_FALSE(fs::exists(out));
    CHECK(plan.width == 8);
    CHECK(plan.height == 6);
    CHECK(plan.dir == out.string());
    REQUIRE(plan.studies.size() == 2);
    CHECK(plan.studies[0].name == "algorithms");
    CHECK(plan.studies[0].runs.size() == 2);
    CHECK(plan.studies[1].name == "lens");
    std::string labels;
    for (const auto& r : plan.runs) labels += r.label + " ";
    CHECK(labels == "pt bdpt pt:lens=pinhole bdpt:lens=pinhole ");
    CHECK(plan.reference_algorithm == "bdpt");
    CHECK(plan.run_options.max_spp == 16);
    CHECK(plan.run_options.seconds == 0);
    CHECK(plan.run_options.schedule_by_spp);
    CHECK(plan.run_options.seed == 7);
    CHECK(plan.reference_options.max_spp == 8 * 16);  // 8 x a run's budget
    CHECK(plan.reference_options.seed == 7 + 1000003);
    CHECK_FALSE(plan.reference_options.schedule_by_spp);
    CHECK(plan.run_options.threads == 1);

    SUBCASE("by time, the default output directory, every study") {
        a.spp = 0;
        a.seconds = 2;
        a.reference_seconds = 3;
        a.out.clear();
        a.algos.clear();
        a.studies = {"all"};
        const ConvergePlan p = plan_converge(a);
        CHECK(p.dir == (fs::path("out") / "converge" / "cornell").string());
        CHECK(p.run_options.seconds == 2);
        CHECK(p.run_options.max_spp == 0);
        CHECK(p.run_options.first_checkpoint == doctest::Approx(0.02));
        CHECK(p.reference_options.seconds == 3);
        CHECK(p.reference_options.max_spp == 0);
        CHECK(p.studies.size() == study_names().size());
    }
    SUBCASE("a run the scene cannot render is refused before anything is written") {
        for (const char* runs : {"pt,pt:rr=off", "lt:heuristic=balance", "pt:max_path_length=10001", "nope"}) {
            CAPTURE(runs);
            a.algos = runs;
            CHECK_THROWS_AS(run_converge(a), std::invalid_argument);
            CHECK_FALSE(fs::exists(out));
        }
        a.algos = "pt:max_path_length=10001";
        CHECK_THROWS_WITH(plan_converge(a), doctest::Contains(max_path_length_problem(10001).c_str()));
        a.algos = "pt:rr=off";
        CHECK_THROWS_WITH(plan_converge(a), doctest::Contains("rr=off needs max_path_length=K"));
    }
}

TEST_CASE("converge's files: the CSVs and JSON files of a fabricated result read back") {
    const fs::path out = fresh_dir("converge-files");
    ConvergeArgs a = small_converge(out.string());
    a.algos = "pt:lens=pinhole,pt";
    a.studies = {"algorithms", "path-length"};
    ConvergePlan plan = plan_converge(a);
    plan.scene_path = "scenes/a \"quoted\" \\ name.toml";  // JSON must escape both
    RunResults results;
    for (const auto& r : plan.runs) results[r.label] = fabricated_result(r.label == "pt" ? 0.02 : 0.04, 16);
    const ReferenceSet references = {{"", Reference{Image(8, 6), Image(8, 6), "bdpt", 128, 9, 1.5}},
                                     {"pinhole", Reference{Image(8, 6), Image(8, 6), "bdpt", 128, 10, 2.5}}};
    const auto runs = measure_runs(plan, references, results);
    REQUIRE(runs.size() == 2 + 4);
    CHECK(runs[0].study == "algorithms");
    CHECK(runs[0].reference == "reference-pinhole.exr");
    CHECK(runs[1].reference == "reference.exr");
    CHECK(runs[0].image == "images/pt_lens-pinhole.exr");
    CHECK(runs[3].label == "pt:max_path_length=2");
    CHECK(runs[3].biased_by_settings);
    CHECK_FALSE(runs[3].verdict.biased);  // excess 0: the fabricated image is all variance
    fs::create_directories(out);
    const ConvergeReport report = write_report_files(plan, references, runs);

    const auto checkpoints = read_csv(report.csv);
    REQUIRE(checkpoints.size() == 2 * plan.runs.size());  // "pt" once, though two studies name it
    CHECK(checkpoints[0].at("algorithm") == "pt:lens=pinhole");
    CHECK(checkpoints[1].at("spp") == "16");
    CHECK(checkpoints[1].at("rel_mse") == "0.04");
    const auto summary = read_csv(report.summary_csv);
    REQUIRE(summary.size() == runs.size());
    CHECK(summary[2].at("study") == "path-length");
    CHECK(summary[2].at("algorithm") == "pt");
    CHECK(summary[2].at("samples_per_second") == "6250");  // 1000 samples in 0.16 s
    CHECK(summary[3].at("biased_by_settings") == "yes");
    // The verdict, quoted, has commas: the image is the line's last column.
    std::ifstream summary_text(report.summary_csv);
    std::string line;
    for (int i = 0; i <= 4; ++i) std::getline(summary_text, line);
    CHECK(line.substr(line.rfind(',') + 1) == "images/pt_max_path_length-2.exr");
    CHECK(line.find(",\"" + runs[3].verdict.text + "\",") != std::string::npos);

    using Json = nlohmann::json;
    const Json meta = Json::parse(std::ifstream(out / "meta.json"));
    CHECK(meta.at("scene") == plan.scene_path);
    CHECK(meta.at("width") == 8);
    CHECK(meta.at("spp") == 16);
    CHECK(meta.at("seconds") == 0);
    CHECK(meta.at("clock") == "wall");
    CHECK(meta.at("rel_mse_epsilon") == kRelMseEpsilon);
    const Json& refs = meta.at("references");
    REQUIRE(refs.size() == 2);
    CHECK(refs.at("scene").at("file") == "reference.exr");
    CHECK(refs.at("pinhole").at("png") == "reference-pinhole.png");
    CHECK(refs.at("pinhole").at("seed") == 10);
    CHECK(refs.at("pinhole").at("seconds") == 2.5);
    REQUIRE(meta.at("studies").size() == 2);
    CHECK(meta.at("studies")[1].at("name") == "path-length");
    CHECK(meta.at("studies")[1].at("runs").size() == 4);
    CHECK(meta.at("studies")[0].at("runs")[0] == "pt:lens=pinhole");
    const Json crops = Json::parse(std::ifstream(out / "crops.json"));
    REQUIRE(crops.size() == 3);
    CHECK(crops[1].at("name") == "mirror");
    CHECK(crops[1].at("width") == crop_regions(plan.base)[1].width);

    SUBCASE("a given reference is named as given") {
        plan.given_reference = "elsewhere/ref.exr";
        write_report_files(plan, references, runs);
        const Json m = Json::parse(std::ifstream(out / "meta.json"));
        CHECK(m.at("references").at("scene").at("file") == "elsewhere/ref.exr");
        CHECK(m.at("references").at("pinhole").at("file") == "reference-pinhole.exr");
    }
}

TEST_CASE("the reference's side-car: written and read back as JSON; each fault names the file and the field") {
    const fs::path dir = fresh_dir("converge-reference");
    fs::create_directories(dir);
    const std::string exr = (dir / "reference.exr").string(), json = (dir / "reference.json").string();
    Image mean(8, 6), variance(8, 6);
    for (std::size_t i = 0; i < mean.pixels.size(); ++i) {
        mean.pixels[i] = Vec3(0.25 * double(i % 5));
        variance.pixels[i] = Vec3(1e-3);
    }
    write_reference(exr, Reference{mean, variance, "bdpt", 4096, 18446744073709551615ull, 12.5}, "scenes/x.toml");
    const Reference back = read_reference(exr);
    CHECK(back.algorithm == "bdpt");
    CHECK(back.spp == 4096);
    CHECK(back.seed == 18446744073709551615ull);
    CHECK(back.seconds == 12.5);
    CHECK(back.mean.pixels[3].x == doctest::Approx(0.75));
    CHECK(back.variance.pixels[3].x == doctest::Approx(1e-3));
    const auto record = nlohmann::json::parse(std::ifstream(json));
    CHECK(record.at("scene") == "scenes/x.toml");
    CHECK(record.at("width") == 8);
    CHECK(record.at("variance") == "reference-variance.exr");

    const std::string good = R"("algorithm": "bdpt", "seed": 3, "seconds": 1.5)";
    const std::vector<std::pair<std::string, std::string>> faults = {
        {"{" + good + R"(, "spp": "lots"})", R"(spp: expected an integer, found "lots")"},
        {"{" + good + R"(, "spp": -3})", "spp: expected an integer >= 1, found -3"},
        {"{" + good + R"(, "spp": 2.5})", "spp: expected an integer, found 2.5"},
        {"{" + good + "}", "spp: missing"},
        {R"({"algorithm": 3, "spp": 8, "seed": 3, "seconds": 1})", "algorithm: expected a string, found 3"},
        {R"({"algorithm": "pt", "spp": 8, "seed": -1, "seconds": 1})", "seed: expected an integer >= 0, found -1"},
        {R"({"algorithm": "pt", "spp": 8, "seed": 1, "seconds": -1})",
         "seconds: expected a number of seconds >= 0, found -1"},
        {"[1, 2]", "expected a JSON object, found array"},
        {R"({"algorithm": "pt", "spp" 8})",
         "byte 27: parse error at line 1, column 27: syntax error while parsing object separator - unexpected "
         "number literal; expected ':'"},
    };
    for (const auto& [text, message] : faults) {
        CAPTURE(text);
        std::ofstream(json) << text;
        Reference ref;
        CHECK(input_error_of([&] { read_reference_record(json, ref); }) == json + ": " + message);
    }

    SUBCASE("through the command: one line, exit status 2, nothing written") {
        std::ofstream(json) << "{" << good << R"(, "spp": "lots"})";
        const fs::path out = fresh_dir("converge-reference-out");
        ConvergeArgs a = small_converge(out.string());
        a.reference = exr;
        CHECK(input_error_of([&] { run_converge(a); }) == json + R"(: spp: expected an integer, found "lots")");
        int status = 0;
        const std::string err = testing::stderr_of([&] { status = run_converge_command(a); });
        CHECK(status == kExitBadInput);
        CHECK(err == "edubpt: " + json + ": spp: expected an integer, found \"lots\"\n");
        CHECK_FALSE(fs::exists(out));
    }
}

TEST_CASE("converge's flags: CLI11 validators refuse bad values in one line") {
    // The parse error of `edubpt converge ARGS` ("" if it parses).
    auto parse_error = [](const std::string& args) -> std::string {
        CLI::App app;
        ConvergeArgs a;
        add_converge_command(app, a);
        try {
            app.parse("converge scenes/cornell.toml " + args, false);
        } catch (const CLI::ParseError& e) {
            return e.what();
        }
        return "";
    };
    for (const char* ok : {"--spp 0", "--spp 16 --reference-spp 0", "--algos pt:max_path_length=10000,bdpt",
                           "--study all --study lens,heuristics", "--reference-algo lt", "--seed 18446744073709551615",
                           "--resolution 40x30 --threads 0 --exposure -2 --memory-limit 0.5 --time 0.5"})
        CHECK_MESSAGE(parse_error(ok).empty(), ok);
    const std::vector<std::pair<std::string, std::string>> refused = {
        {"--spp -1", "--spp: must be between 0 (use --time) and 1000000000"},
        {"--spp lots", "--spp: expected a whole number, found \"lots\""},
        {"--reference-spp 1000000001", "--reference-spp: must be between 0 (use --reference-time) and 1000000000"},
        {"--time 0", "--time: must be a number of seconds > 0 and <= 1e6"},
        {"--reference-time -5", "--reference-time: must be a number of seconds > 0 and <= 1e6"},
        {"--algos pt:max_path_length=10001",
         "--algos: run \"pt:max_path_length=10001\": max_path_length=10001: " + max_path_length_problem(10001)},
        {"--algos pt:max_path_length=-1", "max_path_length=-1: " + max_path_length_problem(-1)},
        {"--algos pt:colour=red", "--algos: run \"pt:colour=red\": colour=red: unknown key"},
        {"--study colour", "--study: colour not in"},
        {"--reference-algo best", "--reference-algo: unknown algorithm \"best\": expected pt,"},
        {"--reference no-such-reference.exr", "--reference: no-such-reference.exr: no such file"},
        {"--resolution 8x6x", "--resolution: 8x6x: expected WIDTHxHEIGHT"},
        {"--threads 1025", "--threads: must be between 0 (all cores) and 1024"},
        {"--seed -1", "--seed: expected an integer in 0..18446744073709551615"},
        {"--exposure 65", "--exposure: must be a number of stops within +-64"},
        {"--memory-limit 0", "--memory-limit: must be"},
        {"--clock sundial", "--clock: sundial not in"},
    };
    for (const auto& [args, words] : refused) {
        const std::string e = parse_error(args);
        CAPTURE(args);
        CAPTURE(e);
        CHECK(e.find(words) != std::string::npos);
        CHECK(e.find('\n') == std::string::npos);
    }
}
