#include "convergence/convergence.h"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "app/flag_rules.h"
#include "camera/camera.h"
#include "core/image.h"
#include "core/input_error.h"
#include "core/render_rules.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "engine/scene_lanes.h"

namespace edubpt {

// ANCHOR: measure_error
ErrorMetrics measure_error(const Image& image, const Image& image_variance, const Image& reference,
                           const Image& reference_variance) {
    if (image.width != reference.width || image.height != reference.height)
        throw std::invalid_argument("measure_error: the image is " + std::to_string(image.width) + "x" +
                                    std::to_string(image.height) + ", the reference " +
                                    std::to_string(reference.width) + "x" + std::to_string(reference.height));
    const bool has_iv = !image_variance.pixels.empty(), has_rv = !reference_variance.pixels.empty();
    const double eps = rel_mse_offset(reference);
    double sq = 0, sq_raw = 0, rel = 0, rel_raw = 0, floor = 0, own = 0, excess = 0, excess_sq = 0;
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double I = image.pixels[i][c], R = reference.pixels[i][c];
            const double var_r = has_rv ? reference_variance.pixels[i][c] : 0.0;
            const double var_i = has_iv ? image_variance.pixels[i][c] : 0.0;
            const double w = 1.0 / (R * R + eps);
            const double d2 = (I - R) * (I - R);
            sq_raw += d2;
            sq += d2 - var_r;  // E[(I - R)^2] = (I - T)^2 + Var R
            rel_raw += d2 * w;
            rel += (d2 - var_r) * w;
            floor += var_r * w;
            own += var_i * w;
            const double e = (d2 - var_r - var_i) * w;  // bias^2 of this pixel, estimated
            excess += e;
            excess_sq += e * e;
        }
    const double n = 3.0 * double(image.pixels.size());
    ErrorMetrics m;
    m.rel_mse = rel / n;
    m.rmse = std::sqrt(std::max(0.0, sq / n));
    m.rel_mse_raw = rel_raw / n;
    m.rmse_raw = std::sqrt(sq_raw / n);
    m.reference_floor = floor / n;
    m.own_rel_var = own / n;
    m.excess = excess / n;
    m.excess_std_error = std::sqrt(std::max(0.0, excess_sq / n - m.excess * m.excess) / n);
    return m;
}
// ANCHOR_END: measure_error

double rel_mse_offset(const Image& reference) {
    double mean_r = 0;
    for (const Vec3& p : reference.pixels) mean_r += p.x + p.y + p.z;
    mean_r /= 3.0 * double(std::max<std::size_t>(1, reference.pixels.size()));
    return kRelMseEpsilon * (mean_r > 0 ? mean_r * mean_r : 1.0);
}

Image relative_error_map(const Image& image, const Image& reference) {
    const double eps = rel_mse_offset(reference);
    Image out(image.width, image.height);
    for (std::size_t i = 0; i < out.pixels.size() && i < reference.pixels.size(); ++i) {
        double e = 0;
        for (int c = 0; c < 3; ++c) {
            const double I = image.pixels[i][c], R = reference.pixels[i][c];
            e += (I - R) * (I - R) / (R * R + eps);
        }
        out.pixels[i] = Vec3(e / 3);
    }
    return out;
}

namespace {

std::vector<std::string> split(const std::string& text, char sep) {
    std::vector<std::string> parts;
    std::stringstream in(text);
    std::string part;
    while (std::getline(in, part, sep)) parts.push_back(part);
    if (!text.empty() && text.back() == sep) parts.emplace_back();
    return parts;
}


}  // namespace

std::string number(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

void write_json_file(const std::string& path, const nlohmann::ordered_json& value) {
    write_text_file(path, value.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n");
}

namespace {

// "12": digits only, within int; std::invalid_argument otherwise.
int whole_number(const std::string& text) {
    int k = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, k);
    if (text.empty() || ec == std::errc::invalid_argument || ptr != end)
        throw std::invalid_argument("expected a whole number, found \"" + text + "\"");
    if (ec == std::errc::result_out_of_range) throw std::out_of_range(text);
    return k;
}

// One KEY=VALUE of a run into `spec`, by the rules render's flags and scene files obey.
void apply_run_option(RunSpec& spec, const std::string& key, const std::string& value) {
    if (key == "heuristic") {
        if (const std::string problem = flag_rules::bdpt_heuristic_problem(value); !problem.empty())
            throw std::invalid_argument(problem);
        spec.heuristic = value;
    } else if (key == "max_path_length") {
        const int k = whole_number(value);
        if (const std::string problem = max_path_length_problem(k); !problem.empty())
            throw std::invalid_argument(problem);
        spec.max_path_length = k;
    } else if (key == "rr") {
        if (value != "on" && value != "off") throw std::invalid_argument("expected on or off");
        spec.russian_roulette = value == "on";
    } else if (key == "lens") {
        if (value == "pinhole") {
            spec.lens_radius = 0.0;
            return;
        }
        std::size_t used = 0;
        const double r = value.empty() ? 0 : std::stod(value, &used);
        if (value.empty() || used != value.size())
            throw std::invalid_argument("expected pinhole or a radius, found \"" + value + "\"");
        if (const std::string problem = lens_radius_problem(r); !problem.empty()) throw std::invalid_argument(problem);
        spec.lens_radius = r;
    } else if (key == "sampler") {
        const auto sampler = parse_sampler(value);
        if (!sampler) throw std::invalid_argument("expected independent or sobol");
        spec.sampler = *sampler;
    } else {
        throw std::invalid_argument("unknown key (heuristic, max_path_length, rr, lens, sampler)");
    }
}

}  // namespace

RunSpec parse_run_spec(const std::string& text) {
    const auto parts = split(text, ':');
    if (parts.empty() || parts[0].empty()) throw std::invalid_argument("empty run \"" + text + "\"");
    RunSpec spec;
    spec.label = text;
    spec.algorithm = parts[0];
    std::set<std::string> keys;
    for (std::size_t i = 1; i < parts.size(); ++i) {
        const auto eq = parts[i].find('=');
        if (eq == std::string::npos)
            throw std::invalid_argument("run \"" + text + "\": \"" + parts[i] + "\" is not KEY=VALUE");
        const std::string key = parts[i].substr(0, eq), value = parts[i].substr(eq + 1);
        if (!keys.insert(key).second) throw std::invalid_argument("run \"" + text + "\": " + key + "= given twice");
        try {
            apply_run_option(spec, key, value);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument("run \"" + text + "\": " + key + "=" + value + ": " + e.what());
        } catch (const std::out_of_range&) {
            throw std::invalid_argument("run \"" + text + "\": " + key + "=" + value + ": out of range");
        }
    }
    return spec;
}

std::vector<RunSpec> parse_run_list(const std::string& list) {
    std::vector<RunSpec> runs;
    for (const auto& item : split(list, ','))
        if (!item.empty()) runs.push_back(parse_run_spec(item));
    if (runs.empty()) throw std::invalid_argument("no run in \"" + list + "\"");
    return runs;
}

Scene apply_run_spec(const Scene& base, const RunSpec& spec) {
    SceneOverrides o;
    o.max_path_length = spec.max_path_length;
    o.russian_roulette = spec.russian_roulette;
    o.lens_radius = spec.lens_radius;
    o.sampler = spec.sampler;
    Scene s = with_overrides(base, o);
    if (!paths_end(s.render))
        throw std::invalid_argument("run \"" + spec.label + "\": rr=off needs max_path_length=K (K > 0)");
    return s;
}

std::string reference_key(const Scene& base, const RunSpec& spec) {
    if (!spec.lens_radius || *spec.lens_radius == base.camera.lens_radius) return "";
    return *spec.lens_radius == 0 ? "pinhole" : "lens-" + number(*spec.lens_radius);
}

bool biased_by_construction(const Scene& base, const RunSpec& spec) {
    return apply_run_spec(base, spec).render.max_path_length > 0;
}

std::vector<std::string> study_names() { return {"algorithms", "heuristics", "path-length", "lens", "sampler"}; }

Study make_study(const std::string& name, const std::function<bool(const std::string&)>& available) {
    Study study;
    study.name = name;
    const std::string best = available("bdpt") ? "bdpt" : "pt";
    std::vector<std::string> labels;
    if (name == "algorithms") {
        study.question = "Which algorithm reaches a given error first?";
        for (const char* a : {"pt", "lt", "lt-connect", "bdpt"})
            if (available(a)) labels.push_back(a);
    } else if (name == "heuristics") {
        study.question = "What do the MIS weights (power, balance, uniform) change at equal time?";
        if (!available("bdpt")) throw std::invalid_argument("study heuristics needs the bdpt algorithm");
        labels = {"bdpt:heuristic=power", "bdpt:heuristic=balance", "bdpt:heuristic=uniform"};
    } else if (name == "path-length") {
        study.question = "Russian roulette against a maximum path length: bias and time.";
        labels = {"pt", "pt:max_path_length=2", "pt:rr=off:max_path_length=4", "pt:rr=off:max_path_length=8"};
    } else if (name == "lens") {
        study.question = "What depth of field costs: pinhole against thin lens, each against its own reference.";
        labels = {"pt:lens=pinhole", "pt"};
        if (best != "pt") {
            labels.push_back(best + ":lens=pinhole");
            labels.push_back(best);
        }
    } else if (name == "sampler") {
        study.question = "What do stratified samples (the sobol sampler) buy each algorithm at equal time?";
        for (const char* a : {"pt", "lt", "lt-connect", "bdpt"})
            if (available(a)) {
                labels.push_back(a);
                labels.push_back(std::string(a) + ":sampler=sobol");
            }
    } else {
        throw std::invalid_argument("unknown study \"" + name + "\" (algorithms, heuristics, path-length, lens, sampler)");
    }
    for (const auto& l : labels) study.runs.push_back(parse_run_spec(l));
    return study;
}

std::string reference_variance_path(const std::string& exr_path) {
    std::filesystem::path p(exr_path);
    return (p.parent_path() / (p.stem().string() + "-variance" + p.extension().string())).string();
}

std::string reference_json_path(const std::string& exr_path) {
    std::filesystem::path p(exr_path);
    return (p.parent_path() / (p.stem().string() + ".json")).string();
}

void write_reference(const std::string& exr_path, const Reference& ref, const std::string& scene) {
    write_image(exr_path, ref.mean);
    write_image(reference_variance_path(exr_path), ref.variance);
    const nlohmann::ordered_json record = {
        {"scene", scene},
        {"algorithm", ref.algorithm},
        {"spp", ref.spp},
        {"seed", ref.seed},
        {"seconds", ref.seconds},
        {"width", ref.mean.width},
        {"height", ref.mean.height},
        {"variance", std::filesystem::path(reference_variance_path(exr_path)).filename().string()},
    };
    write_json_file(reference_json_path(exr_path), record);
}

namespace {

using Json = nlohmann::ordered_json;

// A JSON file's value; malformed JSON fails naming the file and the byte.
Json read_json_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "cannot be read");
    try {
        return Json::parse(in);
    } catch (const Json::parse_error& e) {
        const std::string what = e.what();  // "[json.exception.parse_error.101] parse error at ..."
        const auto id_end = what.find("] ");
        throw InputError(path, "byte " + std::to_string(e.byte) + ": " +
                                   (id_end == std::string::npos ? what : what.substr(id_end + 2)));
    }
}

// The fields of one JSON object, read with errors "FILE: FIELD: expected ..., found VALUE".
class JsonFields {
public:
    JsonFields(const Json& object, const std::string& path) : object_(object), path_(path) {
        if (!object.is_object())
            throw InputError(path, std::string("expected a JSON object, found ") + object.type_name());
    }
    std::string text(const char* key) const {
        const Json& v = at(key);
        if (!v.is_string()) wrong(key, "a string", v);
        return v.get<std::string>();
    }
    // An integer in min..max (JSON keeps those >= 0 as unsigned).
    std::uint64_t whole_number(const char* key, std::uint64_t min,
                               std::uint64_t max = std::numeric_limits<std::uint64_t>::max()) const {
        const Json& v = at(key);
        if (!v.is_number_integer()) wrong(key, "an integer", v);
        if (!v.is_number_unsigned() || v.get<std::uint64_t>() < min)
            wrong(key, "an integer >= " + std::to_string(min), v);
        if (v.get<std::uint64_t>() > max) wrong(key, "an integer <= " + std::to_string(max), v);
        return v.get<std::uint64_t>();
    }
    double seconds(const char* key) const {
        const Json& v = at(key);
        if (!v.is_number() || !(v.get<double>() >= 0)) wrong(key, "a number of seconds >= 0", v);
        return v.get<double>();
    }

private:
    const Json& at(const char* key) const {
        const auto it = object_.find(key);
        if (it == object_.end()) throw InputError(path_, std::string(key) + ": missing");
        return *it;
    }
    [[noreturn]] void wrong(const char* key, const std::string& expected, const Json& value) const {
        throw InputError(path_, std::string(key) + ": expected " + expected + ", found " +
                                    value.dump(-1, ' ', false, Json::error_handler_t::replace));
    }
    const Json& object_;
    std::string path_;
};

}  // namespace

void read_reference_record(const std::string& json_path, Reference& ref) {
    const Json record = read_json_file(json_path);
    const JsonFields fields(record, json_path);
    ref.algorithm = fields.text("algorithm");
    ref.spp = static_cast<std::int64_t>(fields.whole_number("spp", 1, std::numeric_limits<std::int64_t>::max()));
    ref.seed = fields.whole_number("seed", 0);
    ref.seconds = fields.seconds("seconds");
}

Image read_given_reference_image(const std::string& path, int width, int height, const std::string& sized) {
    Image image;
    try {
        image = read_image(path);
    } catch (const std::runtime_error& e) {
        throw InputError("--reference", e.what());
    }
    if (image.width != width || image.height != height)
        throw InputError("--reference", path + ": " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                                            ", " + sized + " " + std::to_string(width) + "x" + std::to_string(height));
    if (const std::string bad = first_bad_pixel(image); !bad.empty())
        throw InputError("--reference", path + ": " + bad + ": a reference must be finite and not negative");
    return image;
}

Reference read_reference(const std::string& exr_path) {
    return read_reference_beside(read_image(exr_path), exr_path);
}

Reference read_reference_beside(Image mean, const std::string& exr_path) {
    Reference ref;
    ref.mean = std::move(mean);
    const std::string vpath = reference_variance_path(exr_path);
    const bool has_variance = std::filesystem::exists(vpath);
    if (has_variance) {
        ref.variance = read_image(vpath);
        if (ref.variance.width != ref.mean.width || ref.variance.height != ref.mean.height)
            throw std::runtime_error(vpath + ": not the size of " + exr_path);
    }
    if (const std::string record = reference_json_path(exr_path); std::filesystem::exists(record))
        read_reference_record(record, ref);
    // Said once every side file was read: a bad one is the only line.
    if (!has_variance)
        std::fprintf(stderr, "edubpt: warning: no %s: the reference's noise is taken as zero\n", vpath.c_str());
    return ref;
}

// ANCHOR: run_convergence
ConvergenceResult run_convergence(int width, int height, const PixelEstimator& estimator,
                                  const Reference& reference, const ConvergenceOptions& options,
                                  const std::function<void(const Checkpoint&)>& on_checkpoint) {
    if (!(options.seconds > 0) && options.max_spp <= 0)
        throw std::invalid_argument("run_convergence: give a time or a number of passes");
    ConvergenceResult result;
    ProgressiveRender progressive(width, height, estimator, options.seed, options.sampler);
    const double step = std::pow(10.0, 1.0 / std::max(1, options.checkpoints_per_decade));
    double next_time = options.first_checkpoint > 0 ? options.first_checkpoint : 1e-3;
    double next_spp = 1;
    const int threads = resolve_threads(options.threads);
    const bool scoring = !reference.mean.pixels.empty();
    auto score = [&] {
        if (!scoring) return;
        const Film& film = progressive.film();
        Checkpoint c{result.seconds, film.passes(),
                     measure_error(film.mean(), film.variance_of_mean(), reference.mean, reference.variance)};
        result.checkpoints.push_back(c);
        if (on_checkpoint) on_checkpoint(c);
    };
    while (true) {
        const std::int64_t passes = progressive.passes();
        const bool out_of_time = options.seconds > 0 && result.seconds >= options.seconds;
        const bool out_of_passes = options.max_spp > 0 && passes >= options.max_spp;
        if (passes > 0 && (out_of_time || out_of_passes)) break;
        const double cpu_start = process_cpu_seconds(), wall_before = progressive.seconds();
        if (!progressive.render_pass(options.cancel, options.threads)) {
            result.interrupted = true;
            break;
        }
        const double cpu_used = (process_cpu_seconds() - cpu_start) / threads;
        // The algorithm's cost only: the scoring below is not counted.
        result.seconds += options.cpu_clock ? cpu_used : progressive.seconds() - wall_before;
        const bool due = options.schedule_by_spp ? double(progressive.passes()) >= next_spp
                                                 : result.seconds >= next_time;
        if (due) {
            score();
            if (options.schedule_by_spp)
                while (next_spp <= double(progressive.passes()))
                    next_spp = std::max(next_spp + 1, std::round(next_spp * step));
            else
                while (next_time <= result.seconds) next_time *= step;
        }
    }
    if (scoring && progressive.passes() > 0 &&
        (result.checkpoints.empty() || result.checkpoints.back().spp != progressive.passes()))
        score();
    result.film = progressive.film();
    result.counters = progressive.counters();
    return result;
}
// ANCHOR_END: run_convergence

double log_log_slope(const std::vector<double>& x, const std::vector<double>& y, double x_min) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
        if (!(x[i] >= x_min && x[i] > 0 && y[i] > 0)) continue;
        const double lx = std::log(x[i]), ly = std::log(y[i]);
        sx += lx; sy += ly; sxx += lx * lx; sxy += lx * ly;
        ++n;
    }
    if (n < 2) return NAN;
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

namespace {
// First time the corrected relMSE is at or below q, interpolated in log-log
// between the checkpoints around it.
std::optional<double> time_to(const std::vector<Checkpoint>& cs, double q) {
    for (std::size_t i = 0; i < cs.size(); ++i) {
        if (cs[i].error.rel_mse > q) continue;
        if (i == 0 || !(cs[i - 1].error.rel_mse > 0) || !(cs[i].error.rel_mse > 0)) return cs[i].seconds;
        const double l0 = std::log(cs[i - 1].error.rel_mse), l1 = std::log(cs[i].error.rel_mse);
        const double f = l0 == l1 ? 1.0 : (l0 - std::log(q)) / (l0 - l1);
        return std::exp(std::log(cs[i - 1].seconds) + f * (std::log(cs[i].seconds) - std::log(cs[i - 1].seconds)));
    }
    return std::nullopt;
}
}  // namespace

// ANCHOR: judge_run
Verdict judge_run(const std::vector<Checkpoint>& cs, bool reference_variance_known) {
    Verdict v;
    if (cs.empty()) {
        v.text = "no checkpoint";
        return v;
    }
    const Checkpoint& last = cs.back();
    v.bias2 = last.error.excess;
    v.bias2_z = last.error.excess_std_error > 0 ? v.bias2 / last.error.excess_std_error : 0;
    std::vector<double> t, e;
    for (const auto& c : cs) {
        t.push_back(c.seconds);
        e.push_back(c.error.rmse);
    }
    v.slope_rmse = log_log_slope(t, e, last.seconds / 10);  // the last decade of the run
    v.seconds_to_1e2 = time_to(cs, 1e-2);
    v.seconds_to_1e3 = time_to(cs, 1e-3);
    // Biased: what is left after the image's own variance is many standard errors
    // above zero and a noticeable part of the error. An unbiased run's is 0 +- noise.
    v.biased = v.bias2_z > 5 && v.bias2 > 0.05 * last.error.rel_mse;
    char buf[256];
    if (last.spp < kMinPassesToJudge || !(last.error.own_rel_var > 0)) {
        // Too few passes, or an image without variance: nothing to measure the error against.
        v.biased = false;
        v.undecided = true;
        std::snprintf(buf, sizeof buf,
                      "cannot tell: %lld passes and an own variance of %.3g; the image's own variance needs %d "
                      "passes or more",
                      static_cast<long long>(last.spp), last.error.own_rel_var, int(kMinPassesToJudge));
    } else if (v.biased && !reference_variance_known) {
        // The error left over may be the reference's own noise, which nothing here measures.
        v.biased = false;
        v.undecided = true;
        std::snprintf(buf, sizeof buf,
                      "cannot tell: bias^2 %.3g (%.0f sigma above 0) may be the reference's own noise, whose "
                      "variance is unknown (no variance image beside it)",
                      v.bias2, v.bias2_z);
    } else if (v.biased && v.bias2 > 0.5 * last.error.rel_mse)
        std::snprintf(buf, sizeof buf,
                      "biased: the error levels off at relMSE %.3g, of which bias^2 %.3g (%.0f sigma above 0; "
                      "reference noise floor %.2g)",
                      last.error.rel_mse, v.bias2, v.bias2_z, last.error.reference_floor);
    else if (v.biased)
        std::snprintf(buf, sizeof buf,
                      "biased: bias^2 %.3g (%.0f sigma above 0) is %.0f %% of relMSE %.3g; the error will level off "
                      "there",
                      v.bias2, v.bias2_z, 100 * v.bias2 / last.error.rel_mse, last.error.rel_mse);
    else
        std::snprintf(buf, sizeof buf,
                      "no bias seen: relMSE %.3g matches the image's own variance %.3g (bias^2 %.2g, %.1f sigma)",
                      last.error.rel_mse, last.error.own_rel_var, v.bias2, v.bias2_z);
    v.text = buf;
    return v;
}
// ANCHOR_END: judge_run

std::vector<CropRegion> crop_regions(const Scene& scene) {
    const Camera camera(scene.camera);
    const int min_size = std::max(8, static_cast<int>(std::lround(0.15 * camera.width())));
    std::vector<CropRegion> regions;
    // A square around the image of `point`, at least `extent` (pixels of the
    // image of `radius`) wide so that what surrounds an object shows too.
    auto add = [&](const std::string& name, const std::string& description, const Vec3& point, double radius,
                   double extent) {
        const auto p = camera.project(camera.lens_center(), point);
        if (!p) return;
        int size = min_size;
        if (const auto q = camera.project(camera.lens_center(), point + Vec3{0, radius, 0}))
            size = std::max(size, static_cast<int>(std::lround(extent * std::abs(q->py - p->py))));
        CropRegion r{name, description, 0, 0, std::min(size, camera.width()), std::min(size, camera.height())};
        r.x = std::clamp(p->px - r.width / 2, 0, camera.width() - r.width);
        r.y = std::clamp(p->py - r.height / 2, 0, camera.height() - r.height);
        regions.push_back(r);
    };
    int light = -1, glass = -1, mirror = -1;
    for (int i = 0; i < static_cast<int>(scene.spheres.size()); ++i) {
        const Sphere& s = scene.spheres[i];
        if (light < 0 && s.is_emitter()) light = i;
        if (glass < 0 && s.material == Material::Glass) glass = i;
        if (mirror < 0 && s.material == Material::Mirror) mirror = i;
    }
    // The caustic: where the line from the light's centre through the glass ball's
    // centre meets the next surface behind the ball.
    if (light >= 0 && glass >= 0) {
        const Sphere& g = scene.spheres[glass];
        const Vec3 d = normalize(g.center - scene.spheres[light].center);
        const Vec3 origin = g.center + d * (g.radius * (1 + 1e-9) + 1e-6);
        if (const auto hit = scene.intersect(origin, d, -1))
            add("caustic", "the caustic under the glass ball", hit->position, 0, 0);
    }
    if (mirror >= 0) add("mirror", "the mirror ball's reflection", scene.spheres[mirror].center, scene.spheres[mirror].radius, 2.2);
    if (light >= 0) add("light", "the area near the light", scene.spheres[light].center, scene.spheres[light].radius, 4);
    return regions;
}

// ANCHOR: bare_ray_rate
namespace {
// The box around the scene's small spheres and the lens: rays start inside the room.
struct RoomBox {
    Vec3 lo, hi;
    explicit RoomBox(const Scene& scene) {
        const Camera camera(scene.camera);
        lo = hi = camera.lens_center();
        for (const Sphere& s : scene.spheres) {
            if (s.radius > 1e3) continue;  // the walls of the box
            lo = Vec3{std::min(lo.x, s.center.x - s.radius), std::min(lo.y, s.center.y - s.radius),
                      std::min(lo.z, s.center.z - s.radius)};
            hi = Vec3{std::max(hi.x, s.center.x + s.radius), std::max(hi.y, s.center.y + s.radius),
                      std::max(hi.z, s.center.z + s.radius)};
        }
    }
    Vec3 point(Rng& rng) const {
        return {lo.x + (hi.x - lo.x) * rng.uniform(), lo.y + (hi.y - lo.y) * rng.uniform(),
                lo.z + (hi.z - lo.z) * rng.uniform()};
    }
};

// Each thread makes its batch with make(rng, batch), then casts it with
// cast(batch, out) again and again for `seconds`, `out` its own kBatch results:
// only the casting is timed. Returns the batch items cast per second over all
// threads, and the sum of cast()'s counts in `found` (so that none is optimised away).
template <class Item, class Out, class Make, class Cast>
double cast_rate(int threads, double seconds, Make&& make, Cast&& cast, std::uint64_t& found) {
    constexpr int kBatch = 4096;  // a multiple of four; as a sample's vertices, in the cache
    const int n = threads > 0 ? threads : omp_get_num_procs();
    using clock = std::chrono::steady_clock;
    clock::time_point start;
    std::uint64_t total = 0, sum = 0;
#pragma omp parallel num_threads(n) reduction(+ : total, sum)
    {
        Rng rng(0xbe7c4, static_cast<std::uint64_t>(omp_get_thread_num()));
        std::vector<Item> batch(kBatch);
        const std::unique_ptr<Out[]> out(new Out[kBatch]);
        make(rng, batch);
#pragma omp barrier
#pragma omp single
        start = clock::now();  // (its implicit barrier: all threads start together)
        while (std::chrono::duration<double>(clock::now() - start).count() < seconds) {
            sum += cast(batch, out.get());
            total += kBatch;
        }
    }
    const double elapsed = std::chrono::duration<double>(clock::now() - start).count();
    found = sum;
    return double(total) / elapsed;
}
}  // namespace

double bare_ray_rate(const Scene& scene, int threads, double seconds, bool four_at_once) {
    const RoomBox box(scene);
    const SceneLanes scene_lanes(scene);
    auto make = [&](Rng& rng, std::vector<Ray>& rays) {
        for (Ray& r : rays) {
            r.origin = box.point(rng);
            const auto [u1, u2] = rng.uniform2();
            r.dir = sample_uniform_sphere(u1, u2);
        }
    };
    auto cast = [&](const std::vector<Ray>& rays, Hit* four) {
        std::uint64_t hits = 0;
        for (std::size_t i = 0; i < rays.size(); i += SceneLanes::kRayLanes) {
            if (four_at_once) {
                const Ray* lanes[SceneLanes::kRayLanes] = {&rays[i], &rays[i + 1], &rays[i + 2], &rays[i + 3]};
                scene_lanes.intersect_rays(lanes, &four[i]);
                for (int k = 0; k < SceneLanes::kRayLanes; ++k) hits += four[i + k].sphere >= 0;
            } else {
                for (int k = 0; k < SceneLanes::kRayLanes; ++k)
                    if (scene_lanes.intersect(rays[i + k].origin, rays[i + k].dir, -1)) ++hits;
            }
        }
        return hits;
    };
    std::uint64_t hits = 0;
    const double rate = cast_rate<Ray, Hit>(threads, seconds, make, cast, hits);
    if (hits == 0) std::fprintf(stderr, "bare_ray_rate: no ray hit anything\n");
    return rate;
}

// Four segments from four points to one, as the BDPT's four connections of one eye
// vertex with a group of four light vertices (SceneLanes::visible_from).
struct FourSegments {
    LaneVec3 p;
    Vec3 q;
    std::uint64_t enclosing = 0;  // the spheres that hold all five points
};

double bare_shadow_ray_rate(const Scene& scene, int threads, double seconds) {
    const RoomBox box(scene);
    const SceneLanes scene_lanes(scene);
    auto make = [&](Rng& rng, std::vector<FourSegments>& groups) {
        for (FourSegments& g : groups) {
            g.q = box.point(rng);
            g.enclosing = scene_lanes.enclosing_spheres(g.q, -1);
            for (int k = 0; k < 4; ++k) {
                const Vec3 p = box.point(rng);
                g.p.x[k] = p.x, g.p.y[k] = p.y, g.p.z[k] = p.z;
                g.enclosing &= scene_lanes.enclosing_spheres(p, -1);
            }
        }
    };
    auto cast = [&](const std::vector<FourSegments>& groups, int* visible) {
        std::uint64_t count = 0;
        for (std::size_t i = 0; i < groups.size(); ++i) {
            const FourSegments& g = groups[i];
            visible[i] = std::popcount(lane_bits(scene_lanes.visible_from(g.p, splat(-1.0), g.q, -1, g.enclosing)));
            count += visible[i];
        }
        return count;
    };
    std::uint64_t visible = 0;
    const double rate = 4 * cast_rate<FourSegments, int>(threads, seconds, make, cast, visible);
    if (visible == 0) std::fprintf(stderr, "bare_shadow_ray_rate: every segment blocked\n");
    return rate;
}
// ANCHOR_END: bare_ray_rate

}  // namespace edubpt
