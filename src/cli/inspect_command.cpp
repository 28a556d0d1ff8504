// `edubpt inspect` (src/cli/inspect_command.h).
#include "cli/inspect_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/bdpt_renderer.h"
#include "app/flag_rules.h"
#include "bdpt/inspect.h"
#include "bdpt/inspect_drawing.h"
#include "core/image.h"
#include "core/input_error.h"
#include "core/scene_file.h"
#include "core/stop_signals.h"

namespace edubpt {

namespace fr = flag_rules;

CLI::App* add_inspect_command(CLI::App& app, InspectArgs& a) {
    CLI::App* c = app.add_subcommand(
        "inspect", "trace one BDPT sample (the lesson's code) and list its subpaths and every connection (s, t)");
    c->add_option("scene", a.scene, "scene file (TOML)")->required();
    c->add_option("--pixel", a.pixel, "the sample's pixel: column X, row Y (from the top left)")
        ->expected(2)
        ->required();
    c->add_option("--sample", a.sample, "which of the pixel's samples: the pass number, 0, 1, ...")
        ->check(fr::whole_number_at_least(0))
        ->capture_default_str();
    c->add_option("--seed", a.seed, "random seed (default: the scene's render.seed)")->check(fr::seed());
    c->add_option("--sampler", a.sampler, fr::kSamplerHelp)->check(fr::sampler());
    c->add_option("--heuristic", a.heuristic, "the MIS heuristic of what the sample adds: power, balance or uniform")
        ->check(fr::bdpt_heuristic())
        ->capture_default_str();
    c->add_flag("--json", a.json, "print JSON (schema: src/bdpt/inspect.md) instead of a table");
    c->add_option("--png-image", a.png_image, "draw the subpaths and connections over the image into this PNG")
        ->check(fr::output_png());
    c->add_option("--png-side", a.png_side, "draw the scene seen from the side (or --view top) into this PNG")
        ->check(fr::output_png());
    c->add_option("--view", a.view, "--png-side: side or top")
        ->check(fr::one_of({"side", "top"}))
        ->each([&a](const std::string&) { a.view_given = true; })
        ->capture_default_str();
    c->add_option("--side-size", a.side_size, "--png-side: its size, WIDTHxHEIGHT")
        ->check(fr::image_size(64, 8192))
        ->each([&a](const std::string&) { a.side_size_given = true; })
        ->capture_default_str();
    c->add_option("--background", a.background, "--png-image: an EXR or PFM of the scene to draw over")
        ->check(fr::linear_image_input());
    c->add_option("--background-spp", a.background_spp,
                  "--png-image without --background: render the scene with this many passes (0: black)")
        ->check(fr::whole_number_in(0, 100000))
        ->each([&a](const std::string&) { a.background_spp_given = true; })
        ->capture_default_str();
    c->add_option("--exposure", a.exposure, "--png-image: multiply the background by 2^EXPOSURE")
        ->check(fr::exposure_stops())
        ->each([&a](const std::string&) { a.exposure_given = true; })
        ->capture_default_str();
    c->add_option("--select", a.select, "S,T: draw connection (s, t) highlighted, with its whole path")
        ->check(fr::connection());
    c->add_option("--memory-limit", a.memory_limit_gib,
                  "refuse to start when the drawings' images would take more than this many GiB")
        ->check(fr::memory_limit())
        ->capture_default_str();
    return c;
}

namespace {

std::string size_text(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

// The rules between flags; CLI11 has checked each flag alone. A flag that acts on a
// drawing not asked for would do nothing: refused.
void check_flag_combinations(const InspectArgs& a) {
    const bool image = !a.png_image.empty(), side = !a.png_side.empty();
    if (a.view_given && !side) throw InputError("--view", "needs --png-side PNG");
    if (a.side_size_given && !side) throw InputError("--side-size", "needs --png-side PNG");
    if (!a.background.empty() && !image) throw InputError("--background", "needs --png-image PNG");
    if (a.background_spp_given && !image) throw InputError("--background-spp", "needs --png-image PNG");
    if (a.background_spp_given && !a.background.empty())
        throw InputError("--background-spp", "not with --background (the background is given)");
    if (a.exposure_given && !image) throw InputError("--exposure", "needs --png-image PNG");
    if (!a.select.empty() && !image && !side) throw InputError("--select", "needs --png-image or --png-side");
    std::error_code ec;
    if (image && side &&
        (a.png_image == a.png_side ||
         std::filesystem::weakly_canonical(a.png_image, ec) == std::filesystem::weakly_canonical(a.png_side, ec)))
        throw InputError("--png-side", a.png_side + ": given twice (--png-image too)");
}

// The drawings' images, refused above --memory-limit before they are made: the
// image view as a render of the scene's size (rendered or read), the side view.
void check_inspect_memory(const InspectArgs& a, const Scene& scene) {
    std::size_t bytes = 0;
    if (!a.png_image.empty()) bytes += render_image_bytes(scene.camera.width, scene.camera.height);
    if (!a.png_side.empty()) {
        const auto [w, h] = *fr::parse_whole_pair(a.side_size, 'x');  // CLI11 checked it
        bytes += render_image_bytes(w, h);
    }
    check_memory(bytes, "the drawings at " + size_text(scene.camera.width, scene.camera.height), a.memory_limit_gib);
}

// The scene, with --seed, prepared; --pixel inside its image.
Scene load_inspect_scene(const InspectArgs& a) {
    SceneOverrides o;
    if (!a.seed.empty()) o.seed = parse_seed("--seed", a.seed);
    if (!a.sampler.empty()) o.sampler = *parse_sampler(a.sampler);  // CLI11 checked the name
    const Scene scene = with_overrides(load_scene(a.scene), o);
    const int px = a.pixel[0], py = a.pixel[1], w = scene.camera.width, h = scene.camera.height;
    if (px < 0 || py < 0 || px >= w || py >= h)
        throw InputError("--pixel", "(" + std::to_string(px) + ", " + std::to_string(py) + ") is outside the " +
                                        size_text(w, h) + " image");
    return scene;
}

// --background, read and of the scene's size; an empty image when not given.
Image read_background(const InspectArgs& a, const Scene& scene) {
    if (a.background.empty()) return {};
    Image background;
    try {
        background = read_image(a.background);
    } catch (const std::runtime_error& e) {
        throw InputError("--background", e.what());
    }
    if (background.width != scene.camera.width || background.height != scene.camera.height)
        throw InputError("--background", a.background + ": " + size_text(background.width, background.height) +
                                             ", the scene's image is " +
                                             size_text(scene.camera.width, scene.camera.height));
    return background;
}

// The index of connection --select S,T in the sample, or -1 (said when it has none).
int selected_connection(const InspectArgs& a, const SampleInspection& in) {
    if (a.select.empty()) return -1;
    const auto [s, t] = *fr::parse_whole_pair(a.select, ',');  // CLI11 checked it
    for (int i = 0; i < int(in.connections.size()); ++i)
        if (in.connections[i].strategy == Strategy{s, t}) return i;
    std::fprintf(stderr, "edubpt inspect: this sample has no connection (%d, %d) to highlight\n", s, t);
    return -1;
}

// --png-image's background: given, or rendered (a signal stops it: then empty), or black.
Image drawing_background(const InspectArgs& a, const Scene& scene, const SampleInspection& in, Image given) {
    if (!a.background.empty()) return given;
    if (a.background_spp == 0) return Image(in.width, in.height);
    BdptRenderer renderer(scene, BdptSettings{});
    if (!renderer.render(a.background_spp) && renderer.passes() == 0) return {};
    return renderer.image();
}

// --png-image: the drawing over the background.
void write_image_drawing(const InspectArgs& a, const SampleInspection& in, int selected, Image background) {
    const double gain = std::exp2(a.exposure);
    for (Vec3& v : background.pixels) v *= gain;
    rasterize(image_view(in, selected), background);
    write_image(a.png_image, background);
}

// --png-side: the scene from the side (or the top), with the sample's paths.
void write_side_drawing(const InspectArgs& a, const SampleInspection& in, int selected) {
    const auto [w, h] = *fr::parse_whole_pair(a.side_size, 'x');  // CLI11 checked it
    Image side(w, h);
    for (Vec3& v : side.pixels) v = Vec3(0.02);
    rasterize(side_view(in, a.view == "top" ? SideView::Top : SideView::Side, w, h, selected), side);
    write_image(a.png_side, side);
}

}  // namespace

int run_inspect_command(const InspectArgs& a) {
    check_flag_combinations(a);
    const Scene scene = load_inspect_scene(a);
    Image background = read_background(a, scene);
    check_inspect_memory(a, scene);
    install_stop_handlers();  // until the end: the drawings are written under it too
    InspectRequest request;
    request.px = a.pixel[0];
    request.py = a.pixel[1];
    request.sample = a.sample;
    request.heuristic = parse_heuristic(a.heuristic);  // CLI11 checked it
    const SampleInspection in = inspect_sample(scene, request);
    const int selected = selected_connection(a, in);
    std::vector<Output> drawings;
    if (!a.png_image.empty()) {
        background = drawing_background(a, scene, in, std::move(background));
        if (background.pixels.empty()) {
            std::fprintf(stderr, "edubpt inspect: interrupted before the background's first pass ended: nothing "
                                 "written; the files there are as they were\n");
            return exit_status_for(stop_signal());
        }
        drawings.push_back({a.png_image, [&] { write_image_drawing(a, in, selected, background); }});
    }
    if (!a.png_side.empty()) drawings.push_back({a.png_side, [&] { write_side_drawing(a, in, selected); }});
    const OutputsWritten written = write_in_turn(drawings);
    std::cout << (a.json ? inspection_json(in) : inspection_table(in));
    std::cout.flush();
    report_outputs("edubpt inspect", written);
    if (stop_signal() != 0) return exit_status_for(stop_signal());
    return written.failed.empty() ? 0 : 1;
}

}  // namespace edubpt
