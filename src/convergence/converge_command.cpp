#include "convergence/converge_command.h"

#include "app/bench.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "app/algorithms.h"
#include "core/image.h"
#include "core/input_error.h"
#include "core/memory_budget.h"
#include "core/progress.h"
#include "core/scene_file.h"
#include "core/stop_signals.h"

#ifndef EDUBPT_SOURCE_DIR
#define EDUBPT_SOURCE_DIR "."
#endif

namespace edubpt {

namespace fs = std::filesystem;

namespace {


std::string opt_number(const std::optional<double>& v) { return v ? number(*v) : ""; }

// "bdpt:heuristic=balance" -> "bdpt_heuristic-balance": a file name.
std::string file_stem(const std::string& label) {
    std::string s = label;
    for (char& c : s) {
        if (c == ':') c = '_';
        else if (c == '=') c = '-';
        else if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
    }
    return s;
}


// A run's scene, camera and estimator; the estimator refers to the first two.
struct RunSetup {
    Scene scene;
    std::unique_ptr<Camera> camera;
    PixelEstimator estimator;
};

std::unique_ptr<RunSetup> setup_run(const Scene& base, const RunSpec& spec) {
    if (!find_algorithm(spec.algorithm))
        throw std::invalid_argument("run \"" + spec.label + "\": unknown algorithm \"" + spec.algorithm + "\"");
    if (spec.heuristic && spec.algorithm != "bdpt")
        throw std::invalid_argument("run \"" + spec.label + "\": heuristic= is a bdpt setting");
    auto r = std::make_unique<RunSetup>();
    r->scene = apply_run_spec(base, spec);
    r->camera = std::make_unique<Camera>(r->scene.camera);
    AlgorithmOptions ao;
    if (spec.heuristic) ao.heuristic = parse_heuristic(*spec.heuristic);
    r->estimator = make_estimator(spec.algorithm, r->scene, *r->camera, ao);
    return r;
}

void parse_resolution(const std::string& text, Scene& scene) {
    // Digits, one x, digits: nothing before, between or after.
    const auto x = text.find('x');
    const auto digits = [](const std::string& d) {
        return !d.empty() && d.size() <= 5 && d.find_first_not_of("0123456789") == std::string::npos;
    };
    const bool ok = x != std::string::npos && digits(text.substr(0, x)) && digits(text.substr(x + 1));
    const int w = ok ? std::stoi(text.substr(0, x)) : 0, h = ok ? std::stoi(text.substr(x + 1)) : 0;
    if (!ok || w < 2 || h < 2 || w > kMaxImageSide || h > kMaxImageSide)
        throw InputError("--resolution", text + ": expected WIDTHxHEIGHT, each 2.." + std::to_string(kMaxImageSide) +
                                             ", e.g. 320x240");
    scene.camera.width = w;
    scene.camera.height = h;
}

// A given reference, read and checked before any work: readable, the runs' size,
// every pixel finite and not negative (and its variance beside it).
Reference checked_reference(const std::string& path, int width, int height) {
    try {
        // The image alone first: refused before read_reference() says anything about its side files.
        const Image mean = read_image(path);
        if (mean.width != width || mean.height != height)
            throw InputError("--reference", path + ": " + std::to_string(mean.width) + "x" +
                                                std::to_string(mean.height) + ", the runs are " +
                                                std::to_string(width) + "x" + std::to_string(height));
        if (const std::string bad = first_bad_pixel(mean); !bad.empty())
            throw InputError("--reference", path + ": " + bad + ": a reference must be finite and not negative");
        Reference ref = read_reference(path);
        if (const std::string bad = first_bad_pixel(ref.variance); !bad.empty())
            throw InputError("--reference", path + ": its variance image: " + bad);
        return ref;
    } catch (const std::runtime_error& e) {
        throw InputError("--reference", e.what());
    }
}

// Every flag that needs no file, before the scene is read.
void check_converge_flags(const ConvergeArgs& a) {
    constexpr double kMaxSeconds = 1e6;
    if (a.spp < 0 || a.spp > 1'000'000'000) throw InputError("--spp", "must be in 1..1000000000");
    if (a.spp == 0 && !(a.seconds > 0 && a.seconds <= kMaxSeconds))
        throw InputError("--time", "must be a number of seconds > 0 and <= 1e6 (or give --spp N)");
    if (a.reference_seconds != 0 && !(a.reference_seconds > 0 && a.reference_seconds <= kMaxSeconds))
        throw InputError("--reference-time", "must be a number of seconds > 0 and <= 1e6");
    if (a.reference_spp < 0 || a.reference_spp > 1'000'000'000)
        throw InputError("--reference-spp", "must be in 1..1000000000");
    if (a.threads < 0 || a.threads > 1024) throw InputError("--threads", "must be between 0 (all cores) and 1024");
    if (!(std::abs(a.exposure) <= 64)) throw InputError("--exposure", "must be a number of stops within +-64");
    check_memory_limit_flag(a.memory_limit_gib);
}

std::string reference_file_name(const std::string& key) {
    return key.empty() ? "reference.exr" : "reference-" + key + ".exr";
}

}  // namespace

CLI::App* add_converge_command(CLI::App& app, ConvergeArgs& a) {
    CLI::App* c = app.add_subcommand(
        "converge", "convergence report: error against a reference as time goes on, equal-time images");
    c->add_option("scene", a.scene, "scene file (TOML)")->required();
    c->add_option("--algos", a.algos,
                  "comma-separated runs: ALGO[:KEY=VALUE...], keys heuristic=power|balance|uniform (bdpt), "
                  "max_path_length=K, rr=on|off, lens=pinhole|RADIUS [default pt,lt,bdpt]");
    c->add_option("--study", a.studies, "preset runs: algorithms, heuristics, path-length, lens, or all; repeatable")
        ->delimiter(',');
    c->add_option("--time", a.seconds, "render time per run, seconds")->capture_default_str();
    c->add_option("--spp", a.spp, "instead of --time: passes per run (checkpoints by passes, deterministic)");
    c->add_option("--reference", a.reference,
                  "reference image (.exr/.pfm; FILE-variance.exr beside it is its variance of the mean); "
                  "default: made by a long run, recorded in OUT/reference.json");
    c->add_option("--reference-algo", a.reference_algo, "algorithm of the reference run [default bdpt, else pt]");
    c->add_option("--reference-time", a.reference_seconds, "reference run time, seconds [default 8 x --time]");
    c->add_option("--reference-spp", a.reference_spp, "reference passes instead of --reference-time");
    c->add_option("--resolution", a.resolution, "WIDTHxHEIGHT instead of the scene's (same sensor, fewer pixels)");
    c->add_option("--threads", a.threads, "threads (0: all cores)")->capture_default_str();
    c->add_option("--seed", a.seed, "random seed of the runs (default: the scene's); the reference uses another");
    c->add_option("-o,--out", a.out, "output directory [default out/converge/SCENE]");
    c->add_option("--clock", a.clock,
                  "how time is measured: wall, or cpu (the process's CPU time / threads: what the run "
                  "would take on cores of its own, for a shared machine)")
        ->check(CLI::IsMember({"wall", "cpu"}))
        ->capture_default_str();
    c->add_option("--exposure", a.exposure, "PNG images only: multiply by 2^EXPOSURE before sRGB")
        ->capture_default_str();
    c->add_option("--memory-limit", a.memory_limit_gib,
                  "refuse to start when the images would take more than this many GiB")
        ->capture_default_str();
    c->add_flag("--no-plot", a.no_plot, "write the CSV and images only, do not run tools/plot_convergence.py");
    c->add_flag("-q,--quiet", a.quiet, "no progress lines");
    return c;
}

ConvergeReport run_converge(const ConvergeArgs& a) {
    check_converge_flags(a);
    Scene base = load_scene(a.scene);
    if (!a.resolution.empty()) parse_resolution(a.resolution, base);
    if (a.seed >= 0) base.render.seed = static_cast<std::uint64_t>(a.seed);
    base.prepare();
    const std::uint64_t seed = base.render.seed;
    const std::uint64_t reference_seed = seed + 1000003;  // independent of every run

    // The studies and their runs; a run shared by several studies renders once.
    auto available = [](const std::string& n) { return find_algorithm(n) != nullptr; };
    std::vector<Study> studies;
    std::vector<std::string> names;
    for (const auto& s : a.studies) {
        if (s == "all")
            for (const auto& n : study_names()) names.push_back(n);
        else
            names.push_back(s);
    }
    if (!a.algos.empty()) {
        Study st;
        st.name = "algorithms";
        st.question = "Which run reaches a given error first?";
        st.runs = parse_run_list(a.algos);
        studies.push_back(st);
    } else if (names.empty()) {
        studies.push_back(make_study("algorithms", available));
    }
    for (const auto& n : names)
        if (!(n == "algorithms" && !a.algos.empty())) studies.push_back(make_study(n, available));
    std::vector<RunSpec> runs;
    std::set<std::string> seen;
    for (const auto& st : studies)
        for (const auto& r : st.runs) {
            if (!find_algorithm(r.algorithm))
                throw std::invalid_argument("run \"" + r.label + "\": unknown algorithm \"" + r.algorithm + "\"");
            setup_run(base, r);  // validate before any rendering
            if (seen.insert(r.label).second) runs.push_back(r);
        }

    const Camera base_camera(base.camera);
    const int W = base_camera.width(), H = base_camera.height();
    const std::string dir =
        a.out.empty() ? (fs::path("out") / "converge" / fs::path(a.scene).stem()).string() : a.out;
    // Before any work or any write: the output directory, the reference algorithm,
    // a given reference, the memory (each run's film, the references, their images).
    check_creatable_directory(a.out.empty() ? "--out" : "-o", dir);
    const std::string ref_algo = !a.reference_algo.empty() ? a.reference_algo : (available("bdpt") ? "bdpt" : "pt");
    if (!available(ref_algo)) throw InputError("--reference-algo", ref_algo + ": unknown algorithm");
    std::optional<Reference> given_reference;
    if (!a.reference.empty()) given_reference = checked_reference(a.reference, W, H);
    check_memory(render_image_bytes(W, H) * 3, "converge at " + std::to_string(W) + "x" + std::to_string(H),
                 a.memory_limit_gib);
    for (const auto& w : base.warnings) std::fprintf(stderr, "%s\n", w.c_str());
    install_stop_handlers();  // a signal stops the runs; the files written so far stay whole
    fs::create_directories(fs::path(dir) / "images");
    const int threads = resolve_threads(a.threads);
    if (!a.quiet)
        std::fprintf(stderr, "edubpt converge: %s at %dx%d, %zu runs of %s, %d threads -> %s\n", a.scene.c_str(), W, H,
                     runs.size(), a.spp > 0 ? (std::to_string(a.spp) + " passes").c_str()
                                            : (number(a.seconds) + " s").c_str(),
                     threads, dir.c_str());

    // References, one per distinct camera (pinhole and thin lens are different images).
    std::map<std::string, Reference> references;
    for (const auto& r : runs) {
        const std::string key = reference_key(base, r);
        if (references.count(key)) continue;
        const std::string path = (fs::path(dir) / reference_file_name(key)).string();
        if (key.empty() && given_reference) {
            const Reference& ref = *given_reference;
            write_image((fs::path(dir) / "reference.png").string(), ref.mean, a.exposure);
            references[key] = ref;
            continue;
        }
        RunSpec spec = parse_run_spec(ref_algo);
        spec.lens_radius = r.lens_radius;
        auto setup = setup_run(base, spec);
        ConvergenceOptions ro;
        ro.seed = reference_seed;
        ro.threads = threads;
        ro.cpu_clock = a.clock == "cpu";
        ro.seconds = a.reference_spp > 0 ? 0 : (a.reference_seconds > 0 ? a.reference_seconds
                                                                        : 8 * (a.spp > 0 ? 1.0 : a.seconds));
        ro.max_spp = a.reference_spp > 0 ? a.reference_spp : (a.spp > 0 && !(a.reference_seconds > 0) ? 8 * a.spp : 0);
        if (ro.max_spp > 0) ro.seconds = 0;
        if (!a.quiet)
            std::fprintf(stderr, "  reference%s%s: %s, %s ...\n", key.empty() ? "" : " ", key.c_str(), ref_algo.c_str(),
                         ro.max_spp > 0 ? (std::to_string(ro.max_spp) + " passes").c_str()
                                        : (number(ro.seconds) + " s").c_str());
        const ConvergenceResult rr = run_convergence(W, H, setup->estimator, Reference{}, ro);
        if (rr.interrupted) throw std::runtime_error("interrupted while making the reference");
        Reference ref{rr.film.mean(), rr.film.variance_of_mean(), ref_algo, rr.film.passes(), reference_seed,
                      rr.seconds};
        write_reference(path, ref, a.scene);
        write_image((fs::path(path).replace_extension(".png")).string(), ref.mean, a.exposure);
        references[key] = ref;
    }

    // The runs.
    std::map<std::string, ConvergeReport::Run> done;
    for (const auto& r : runs) {
        auto setup = setup_run(base, r);
        const std::string key = reference_key(base, r);
        ConvergenceOptions co;
        co.seconds = a.spp > 0 ? 0 : a.seconds;
        co.max_spp = a.spp;
        co.schedule_by_spp = a.spp > 0;
        co.cpu_clock = a.clock == "cpu";
        co.threads = threads;
        co.seed = seed;
        co.first_checkpoint = co.seconds > 0 ? std::min(0.05, co.seconds / 100) : 0.05;
        const bool tty = !a.quiet && isatty(2);
        ConvergeReport::Run run;
        run.label = r.label;
        run.algorithm = r.algorithm;
        run.reference = reference_file_name(key);  // the PNG beside it is in `dir` in any case
        run.biased_by_settings = biased_by_construction(base, r);
        run.result = run_convergence(W, H, setup->estimator, references.at(key), co, [&](const Checkpoint& c) {
            if (tty)
                std::fprintf(stderr, "\r  %-28s %7.2f s %6lld spp  relMSE %.3e   ", r.label.c_str(), c.seconds,
                             static_cast<long long>(c.spp), c.error.rel_mse);
        });
        if (run.result.interrupted) throw std::runtime_error("interrupted during run " + r.label);
        run.verdict = judge_run(run.result.checkpoints);
        const Image image = run.result.film.mean();
        run.image = (fs::path("images") / (file_stem(r.label) + ".exr")).string();
        write_image((fs::path(dir) / run.image).string(), image);
        write_image((fs::path(dir) / "images" / (file_stem(r.label) + ".png")).string(), image, a.exposure);
        if (!a.quiet) {
            const auto& last = run.result.checkpoints.back();
            std::fprintf(stderr, "%s  %-28s %7.2f s %6lld spp  relMSE %.3e  RMSE %.3e  %s%s\n", tty ? "\r" : "",
                         r.label.c_str(), last.seconds, static_cast<long long>(last.spp), last.error.rel_mse,
                         last.error.rmse, run.verdict.biased ? "BIASED" : "unbiased",
                         run.biased_by_settings ? " (by its settings)" : "");
        }
        if (run.result.counters.rejected() > 0)
            std::fprintf(stderr, "  %s: rejected samples: %llu non-finite, %llu negative\n", r.label.c_str(),
                         static_cast<unsigned long long>(run.result.counters.non_finite),
                         static_cast<unsigned long long>(run.result.counters.negative));
        done[r.label] = std::move(run);
    }

    // The files: convergence.csv (every checkpoint), summary.csv (every run of every study).
    ConvergeReport report;
    report.dir = dir;
    report.csv = (fs::path(dir) / "convergence.csv").string();
    report.summary_csv = (fs::path(dir) / "summary.csv").string();
    std::ostringstream csv;
    csv << "algorithm,seconds,spp,rel_mse,rmse,rel_mse_raw,rmse_raw,reference_floor,own_rel_var,bias2,bias2_std_error\n";
    for (const auto& r : runs)
        for (const auto& c : done.at(r.label).result.checkpoints)
            csv << r.label << ',' << number(c.seconds) << ',' << c.spp << ',' << number(c.error.rel_mse) << ','
                << number(c.error.rmse) << ',' << number(c.error.rel_mse_raw) << ',' << number(c.error.rmse_raw) << ','
                << number(c.error.reference_floor) << ',' << number(c.error.own_rel_var) << ','
                << number(c.error.excess) << ',' << number(c.error.excess_std_error) << '\n';
    write_text_file(report.csv, csv.str());

    std::ostringstream sum;
    sum << "study,algorithm,base_algorithm,reference,seconds,spp,samples_per_second,rays_per_second,rel_mse,rmse,"
           "reference_floor,bias2,bias2_z,slope_rmse,seconds_to_1e-2,seconds_to_1e-3,biased_by_settings,biased,verdict,"
           "image\n";
    for (const auto& st : studies)
        for (const auto& r : st.runs) {
            ConvergeReport::Run run = done.at(r.label);
            run.study = st.name;
            const auto& last = run.result.checkpoints.back();
            const double secs = run.result.seconds;
            sum << st.name << ',' << r.label << ',' << r.algorithm << ',' << run.reference << ',' << number(secs) << ','
                << last.spp << ',' << number(double(run.result.counters.samples) / secs) << ','
                << number(double(run.result.counters.rays) / secs) << ',' << number(last.error.rel_mse) << ','
                << number(last.error.rmse) << ',' << number(last.error.reference_floor) << ','
                << number(run.verdict.bias2) << ',' << number(run.verdict.bias2_z) << ','
                << number(run.verdict.slope_rmse) << ',' << opt_number(run.verdict.seconds_to_1e2) << ','
                << opt_number(run.verdict.seconds_to_1e3) << ',' << (run.biased_by_settings ? "yes" : "no") << ','
                << (run.verdict.biased ? "biased" : "unbiased") << ",\"" << run.verdict.text << "\"," << run.image
                << '\n';
            report.runs.push_back(run);
        }
    write_text_file(report.summary_csv, sum.str());

    // crops.json and meta.json for the plotting script.
    std::ostringstream crops;
    crops << "[\n";
    const auto regions = crop_regions(base);
    for (std::size_t i = 0; i < regions.size(); ++i) {
        const auto& c = regions[i];
        crops << "  {\"name\": " << json_string(c.name) << ", \"description\": " << json_string(c.description)
              << ", \"x\": " << c.x << ", \"y\": " << c.y << ", \"width\": " << c.width << ", \"height\": " << c.height
              << "}" << (i + 1 < regions.size() ? "," : "") << "\n";
    }
    crops << "]\n";
    write_text_file((fs::path(dir) / "crops.json").string(), crops.str());

    std::ostringstream meta;
    const std::time_t now = std::time(nullptr);
    char date[64];
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    meta << "{\n  \"scene\": " << json_string(a.scene) << ",\n  \"width\": " << W << ",\n  \"height\": " << H
         << ",\n  \"seconds\": " << number(a.spp > 0 ? 0 : a.seconds) << ",\n  \"spp\": " << a.spp
         << ",\n  \"threads\": " << threads << ",\n  \"hardware_threads\": " << std::thread::hardware_concurrency()
         << ",\n  \"machine\": " << json_string(cpu_model()) << ",\n  \"date\": " << json_string(date)
         << ",\n  \"exposure\": " << number(a.exposure) << ",\n  \"clock\": " << json_string(a.clock)
         << ",\n  \"seed\": " << seed << ",\n  \"rel_mse_epsilon\": " << number(kRelMseEpsilon)
         << ",\n  \"references\": {";
    bool first = true;
    for (const auto& [key, ref] : references) {
        meta << (first ? "" : ",") << "\n    " << json_string(key.empty() ? "scene" : key) << ": {\"file\": "
             << json_string(key.empty() && !a.reference.empty() ? a.reference : reference_file_name(key))
             << ", \"png\": " << json_string(fs::path(reference_file_name(key)).replace_extension(".png").string())
             << ", \"algorithm\": " << json_string(ref.algorithm) << ", \"spp\": " << ref.spp
             << ", \"seed\": " << ref.seed << ", \"seconds\": " << number(ref.seconds) << "}";
        first = false;
    }
    meta << "\n  },\n  \"studies\": [";
    for (std::size_t i = 0; i < studies.size(); ++i) {
        meta << (i ? "," : "") << "\n    {\"name\": " << json_string(studies[i].name)
             << ", \"question\": " << json_string(studies[i].question) << ", \"runs\": [";
        for (std::size_t j = 0; j < studies[i].runs.size(); ++j)
            meta << (j ? ", " : "") << json_string(studies[i].runs[j].label);
        meta << "]}";
    }
    meta << "\n  ]\n}\n";
    write_text_file((fs::path(dir) / "meta.json").string(), meta.str());

    // The plots and the page.
    const fs::path source(EDUBPT_SOURCE_DIR);
    const fs::path python = source / ".venv" / "bin" / "python", script = source / "tools" / "plot_convergence.py";
    if (!a.no_plot) {
        if (fs::exists(python) && fs::exists(script)) {
            const std::string cmd = "'" + python.string() + "' '" + script.string() + "' '" + dir + "'" +
                                    (a.quiet ? " >/dev/null" : "");
            if (std::system(cmd.c_str()) == 0)
                report.report = (fs::path(dir) / "report.md").string();
            else
                std::fprintf(stderr, "edubpt converge: %s failed; the CSV and images are in %s\n",
                             script.string().c_str(), dir.c_str());
        } else {
            std::fprintf(stderr,
                         "edubpt converge: no plots: %s not found (run tools/setup); then: %s %s %s\n",
                         python.string().c_str(), python.string().c_str(), script.string().c_str(), dir.c_str());
        }
    }
    return report;
}

int run_converge_command(const ConvergeArgs& args) {
    try {
        const ConvergeReport r = run_converge(args);
        std::printf("%-12s %-30s %8s %7s %11s %11s %10s %10s  %s\n", "study", "run", "seconds", "spp", "relMSE", "RMSE",
                    "t(1e-2)", "t(1e-3)", "verdict");
        for (const auto& run : r.runs) {
            const auto& last = run.result.checkpoints.back();
            auto t = [](const std::optional<double>& v) {
                if (!v) return std::string("-");
                char buf[32];
                std::snprintf(buf, sizeof buf, "%.3g s", *v);
                return std::string(buf);
            };
            std::printf("%-12s %-30s %8.2f %7lld %11.3e %11.3e %10s %10s  %s\n", run.study.c_str(), run.label.c_str(),
                        last.seconds, static_cast<long long>(last.spp), last.error.rel_mse, last.error.rmse,
                        t(run.verdict.seconds_to_1e2).c_str(), t(run.verdict.seconds_to_1e3).c_str(),
                        run.verdict.text.c_str());
        }
        std::printf("CSV: %s\nsummary: %s\n", r.csv.c_str(), r.summary_csv.c_str());
        if (!r.report.empty()) std::printf("report: %s\n", r.report.c_str());
        return 0;
    } catch (const SceneError& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    } catch (const std::runtime_error& e) {
        if (stop_signal() == 0) throw;
        std::fprintf(stderr, "edubpt converge: %s; the files written before are complete\n", e.what());
        return exit_status_for(stop_signal());
    } catch (const InputError& e) {  // "--flag: message"
        std::fprintf(stderr, "%s\n", e.what());
        return kExitBadInput;
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "edubpt: %s\n", e.what());
        return kExitBadInput;
    }
}

}  // namespace edubpt
