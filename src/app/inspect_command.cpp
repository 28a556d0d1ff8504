// `edubpt inspect` (src/app/inspect_command.h).
#include "app/inspect_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "bdpt/inspect.h"
#include "bdpt/inspect_drawing.h"
#include "core/image.h"
#include "core/scene_file.h"

namespace edubpt {

CLI::App* add_inspect_command(CLI::App& app, InspectArgs& a) {
    CLI::App* c = app.add_subcommand(
        "inspect", "trace one BDPT sample (the lesson's code) and list its subpaths and every connection (s, t)");
    c->add_option("scene", a.scene, "scene file (TOML)")->required();
    c->add_option("--pixel", a.pixel, "the sample's pixel: column X, row Y (from the top left)")
        ->expected(2)
        ->required();
    c->add_option("--sample", a.sample, "which of the pixel's samples: the pass number, 0, 1, ...")
        ->capture_default_str();
    c->add_option("--seed", a.seed, "random seed (default: the scene's render.seed)");
    c->add_option("--heuristic", a.heuristic, "the MIS heuristic of what the sample adds: power, balance or uniform")
        ->capture_default_str();
    c->add_flag("--json", a.json, "print JSON (schema: src/bdpt/inspect.md) instead of a table");
    c->add_option("--png-image", a.png_image, "draw the subpaths and connections over the image into this PNG");
    c->add_option("--png-side", a.png_side, "draw the scene seen from the side (or --view top) into this PNG");
    c->add_option("--view", a.view, "--png-side: side or top")->capture_default_str();
    c->add_option("--side-size", a.side_size, "--png-side: its size, WIDTHxHEIGHT")->capture_default_str();
    c->add_option("--background", a.background, "--png-image: an EXR or PFM of the scene to draw over");
    c->add_option("--background-spp", a.background_spp,
                  "--png-image without --background: render the scene with this many passes (0: black)")
        ->capture_default_str();
    c->add_option("--exposure", a.exposure, "--png-image: multiply the background by 2^EXPOSURE")
        ->capture_default_str();
    c->add_option("--select", a.select, "S,T: draw connection (s, t) highlighted, with its whole path");
    return c;
}

namespace {

struct BadInput : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

void check_png(const std::string& flag, const std::string& path) {
    if (path.empty()) return;
    if (std::filesystem::path(path).extension() != ".png") throw BadInput(flag + ": " + path + ": must end in .png");
    const auto dir = std::filesystem::path(path).parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir))
        throw BadInput(flag + ": " + path + ": directory " + dir.string() + " does not exist");
}

// "WxH" or "S,T": two integers around `sep`.
bool parse_pair(const std::string& text, char sep, int& a, int& b) {
    const auto at = text.find(sep);
    if (at == std::string::npos) return false;
    try {
        std::size_t n1 = 0, n2 = 0;
        a = std::stoi(text.substr(0, at), &n1);
        b = std::stoi(text.substr(at + 1), &n2);
        return n1 == at && n2 == text.size() - at - 1;
    } catch (const std::exception&) {
        return false;
    }
}

int run(const InspectArgs& a) {
    // Every check before any work.
    Heuristic heuristic;
    try {
        heuristic = parse_heuristic(a.heuristic);
    } catch (const std::invalid_argument& e) {
        throw BadInput(std::string("--heuristic: ") + e.what());
    }
    if (heuristic == Heuristic::Maximum)
        throw BadInput("--heuristic: the BDPT's ratio recurrence supports power, balance and uniform");
    if (a.sample < 0) throw BadInput("--sample: must be >= 0");
    if (a.seed < -1) throw BadInput("--seed: must be >= 0");
    check_png("--png-image", a.png_image);
    check_png("--png-side", a.png_side);
    if (a.view != "side" && a.view != "top") throw BadInput("--view: " + a.view + ": expected side or top");
    int side_w = 0, side_h = 0;
    if (!parse_pair(a.side_size, 'x', side_w, side_h) || side_w < 64 || side_h < 64 || side_w > 8192 || side_h > 8192)
        throw BadInput("--side-size: " + a.side_size + ": expected WIDTHxHEIGHT, each 64 to 8192, e.g. 800x600");
    if (a.background_spp < 0 || a.background_spp > 100000) throw BadInput("--background-spp: must be 0 to 100000");
    if (!std::isfinite(a.exposure)) throw BadInput("--exposure: must be a finite number");
    int sel_s = -1, sel_t = -1;
    if (!a.select.empty() && (!parse_pair(a.select, ',', sel_s, sel_t) || sel_s < 0 || sel_t < 0))
        throw BadInput("--select: " + a.select + ": expected S,T, e.g. 1,2");
    if (!a.background.empty()) {
        const auto ext = std::filesystem::path(a.background).extension();
        if (ext != ".exr" && ext != ".pfm") throw BadInput("--background: " + a.background + ": must be .exr or .pfm");
        if (!std::filesystem::is_regular_file(a.background))
            throw BadInput("--background: " + a.background + ": no such file");
    }

    Scene scene = load_scene(a.scene);
    if (a.seed >= 0) scene.render.seed = std::uint64_t(a.seed);
    scene.prepare();
    const int px = a.pixel[0], py = a.pixel[1];
    if (px < 0 || py < 0 || px >= scene.camera.width || py >= scene.camera.height)
        throw BadInput("--pixel: (" + std::to_string(px) + ", " + std::to_string(py) + ") is outside the " +
                       std::to_string(scene.camera.width) + "x" + std::to_string(scene.camera.height) + " image");
    Image background;
    if (!a.background.empty()) {
        background = read_image(a.background);
        if (background.width != scene.camera.width || background.height != scene.camera.height)
            throw BadInput("--background: " + a.background + ": " + std::to_string(background.width) + "x" +
                           std::to_string(background.height) + ", the scene's image is " +
                           std::to_string(scene.camera.width) + "x" + std::to_string(scene.camera.height));
    }

    InspectRequest request;
    request.px = px;
    request.py = py;
    request.sample = a.sample;
    request.heuristic = heuristic;
    const SampleInspection in = inspect_sample(scene, request);
    int selected = -1;
    for (int i = 0; i < int(in.connections.size()); ++i)
        if (in.connections[i].s == sel_s && in.connections[i].t == sel_t) selected = i;
    if (sel_s >= 0 && selected < 0)
        std::fprintf(stderr, "edubpt inspect: this sample has no connection (%d, %d) to highlight\n", sel_s, sel_t);

    if (!a.png_image.empty()) {
        if (a.background.empty()) {
            background = Image(in.width, in.height);
            if (a.background_spp > 0) {
                BdptRenderer renderer(scene, BdptSettings{});
                renderer.render(a.background_spp);
                background = renderer.image();
            }
        }
        const double gain = std::exp2(a.exposure);
        for (Vec3& v : background.pixels) v *= gain;
        rasterize(image_view(in, selected), background);
        write_image(a.png_image, background);
    }
    if (!a.png_side.empty()) {
        Image side(side_w, side_h);
        for (Vec3& v : side.pixels) v = Vec3(0.02);
        rasterize(side_view(in, a.view == "top" ? SideView::Top : SideView::Side, side_w, side_h, selected), side);
        write_image(a.png_side, side);
    }
    std::cout << (a.json ? inspection_json(in) : inspection_table(in));
    return 0;
}

}  // namespace

int run_inspect_command(const InspectArgs& a) {
    try {
        return run(a);
    } catch (const BadInput& e) {
        std::fprintf(stderr, "edubpt: %s\n", e.what());
        return 2;
    }
}

}  // namespace edubpt
