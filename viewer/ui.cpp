#include "viewer/ui.h"

#include <GL/gl.h>
#include <imgui.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>

#include <stb_image_write.h>

#include "core/image.h"
#include "core/progress.h"
#include "viewer/inspect_panel.h"

namespace edubpt::viewer {

// ---------------------------------------------------------------- display
namespace {

// 8-bit display values by table lookup: thresholds[k] is the smallest linear
// value that maps to k + 1, found by bisection on the mapping itself, so the
// sRGB table gives exactly the command line's PNG (to_srgb8), only faster.
struct DisplayTable {
    std::array<double, 255> thresholds;
    std::vector<unsigned char> guess;  // by the float's top bits: within a step or two
    explicit DisplayTable(const std::function<int(double)>& f) : guess(kBuckets) {
        for (int k = 1; k <= 255; ++k) {
            double lo = 0, hi = 1;
            for (;;) {
                const double mid = 0.5 * (lo + hi);
                if (mid <= lo || mid >= hi) break;
                (f(mid) >= k ? hi : lo) = mid;
            }
            thresholds[k - 1] = hi;
        }
        for (std::uint32_t b = 0; b < kBuckets; ++b) {
            const double v = std::bit_cast<float>(b << kShift);
            guess[b] = static_cast<unsigned char>(
                std::upper_bound(thresholds.begin(), thresholds.end(), v) - thresholds.begin());
        }
    }
    unsigned char operator()(double v) const {
        if (!(v > 0)) return 0;
        if (v >= 1) return 255;
        int k = guess[std::bit_cast<std::uint32_t>(static_cast<float>(v)) >> kShift];
        while (k < 255 && v >= thresholds[k]) ++k;     // exact: the same answer as
        while (k > 0 && v < thresholds[k - 1]) --k;    // a binary search on thresholds
        return static_cast<unsigned char>(k);
    }
    static constexpr int kShift = 15;
    static constexpr std::uint32_t kBuckets = (0x3f800000u >> kShift) + 1;  // floats below 1
};

const DisplayTable& srgb_table() {
    static const DisplayTable t([](double v) { return int(to_srgb8(v)); });
    return t;
}
const DisplayTable& gamma_table() {
    static const DisplayTable t([](double v) {
        if (!(v > 0)) return 0;
        if (v >= 1) return 255;
        return int(std::lround(std::pow(v, 1 / 2.2) * 255));
    });
    return t;
}

using Rgba = std::vector<std::uint32_t>;

std::uint32_t pack(unsigned r, unsigned g, unsigned b) { return r | (g << 8) | (b << 16) | (0xffu << 24); }

Rgba tonemap(const Image& im, double exposure, bool srgb) {
    const DisplayTable& t = srgb ? srgb_table() : gamma_table();
    const double scale = std::exp2(exposure);
    Rgba out(im.pixels.size());
    for (size_t i = 0; i < out.size(); ++i) {
        const Vec3& v = im.pixels[i];
        out[i] = pack(t(v.x * scale), t(v.y * scale), t(v.z * scale));
    }
    return out;
}

// Weights in [0, 1] as grey levels, linear: a weight of 0.5 is mid grey.
Rgba weight_map(const Image& im) {
    Rgba out(im.pixels.size());
    for (size_t i = 0; i < out.size(); ++i) {
        const auto g = static_cast<unsigned>(std::lround(std::clamp(im.pixels[i].x, 0.0, 1.0) * 255));
        out[i] = pack(g, g, g);
    }
    return out;
}

// A perceptual dark-to-bright colour ramp (close to "inferno").
ImVec4 ramp(double u) {
    static const float stops[][3] = {{0.00f, 0.00f, 0.02f}, {0.26f, 0.04f, 0.41f}, {0.58f, 0.15f, 0.40f},
                                     {0.87f, 0.32f, 0.23f}, {0.99f, 0.65f, 0.04f}, {0.99f, 1.00f, 0.64f}};
    // NaN (an error that cannot be measured) gets the top colour: int(NaN) would
    // index anywhere.
    u = std::isnan(u) ? 5.0 : std::clamp(u, 0.0, 1.0) * 5;
    const int i = std::min(4, int(u));
    const float f = float(u - i);
    return {stops[i][0] + f * (stops[i + 1][0] - stops[i][0]), stops[i][1] + f * (stops[i + 1][1] - stops[i][1]),
            stops[i][2] + f * (stops[i + 1][2] - stops[i][2]), 1};
}

// Relative squared error on a log scale from 1e-4 to 10.
Rgba error_colours(const Image& im) {
    Rgba out(im.pixels.size());
    for (size_t i = 0; i < out.size(); ++i) {
        const double e = im.pixels[i].x;
        const ImVec4 c = ramp((std::log10(std::max(e, 1e-12)) + 4) / 5);
        out[i] = pack(unsigned(c.x * 255), unsigned(c.y * 255), unsigned(c.z * 255));
    }
    return out;
}

std::string rgb_text(const Vec3& v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.4g %.4g %.4g", v.x, v.y, v.z);
    return buf;
}


ImVec2 operator+(ImVec2 a, ImVec2 b) { return {a.x + b.x, a.y + b.y}; }

constexpr ImGuiWindowFlags kPanel = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                    ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings;

void place(const Rect& r) {
    ImGui::SetNextWindowPos({r.x, r.y}, ImGuiCond_Always);
    ImGui::SetNextWindowSize({r.w, r.h}, ImGuiCond_Always);
}

const char* kHeuristics[] = {"power", "balance", "uniform"};
Heuristic heuristic_of(int i) {
    return i == 1 ? Heuristic::Balance : i == 2 ? Heuristic::Uniform : Heuristic::Power;
}
int index_of(Heuristic h) { return h == Heuristic::Balance ? 1 : h == Heuristic::Uniform ? 2 : 0; }

}  // namespace

struct ViewerUi::Texture {
    GLuint id = 0;
    int width = 0, height = 0;
    Texture() {
        glGenTextures(1, &id);
        glBindTexture(GL_TEXTURE_2D, id);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP);
        filter(true);
    }
    ~Texture() { glDeleteTextures(1, &id); }
    void filter(bool nearest) {
        glBindTexture(GL_TEXTURE_2D, id);
        const GLint f = nearest ? GL_NEAREST : GL_LINEAR;
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, f);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, f);
    }
    void upload(const Rgba& rgba, int w, int h) {
        glBindTexture(GL_TEXTURE_2D, id);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
        if (w == width && h == height)
            glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
        else
            glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
        width = w;
        height = h;
    }
    ImTextureID im() const { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(id)); }
};

// ---------------------------------------------------------------- setup
void setup_imgui(float font_size) {
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // the layout is fixed; nothing to remember
    ImGui::StyleColorsDark();
    ImGuiStyle& style = ImGui::GetStyle();
    style.WindowRounding = 0;
    style.WindowBorderSize = 1;
    const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    if (font_size > 0 && std::filesystem::exists(font))
        io.Fonts->AddFontFromFileTTF(font, font_size);
    else
        io.Fonts->AddFontDefault();
}

void save_framebuffer_png(const std::string& path, int w, int h) {
    std::vector<unsigned char> rgba(size_t(w) * h * 4), flipped(rgba.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    for (int y = 0; y < h; ++y)  // OpenGL reads bottom-up
        std::copy_n(&rgba[size_t(h - 1 - y) * w * 4], size_t(w) * 4, &flipped[size_t(y) * w * 4]);
    for (size_t i = 3; i < flipped.size(); i += 4) flipped[i] = 255;
    const std::string tmp = path + ".tmp.png";
    if (!stbi_write_png(tmp.c_str(), w, h, 4, flipped.data(), w * 4))
        throw std::runtime_error(path + ": cannot write screenshot");
    std::filesystem::rename(tmp, path);
}

double framebuffer_spread(const Rect& r, int fb_height) {
    const int w = int(r.w), h = int(r.h);
    if (w <= 0 || h <= 0) return 0;
    std::vector<unsigned char> rgba(size_t(w) * h * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(int(r.x), fb_height - int(r.y) - h, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    double sum = 0, sq = 0;
    for (size_t i = 0; i < rgba.size(); i += 4) {
        const double g = (rgba[i] + rgba[i + 1] + rgba[i + 2]) / 3.0;
        sum += g;
        sq += g * g;
    }
    const double n = double(w) * h, m = sum / n;
    return std::sqrt(std::max(0.0, sq / n - m * m));
}

// ---------------------------------------------------------------- layout
std::string Layout::to_json() const {
    std::ostringstream o;
    auto rect = [&](const char* name, const Rect& r) {
        o << "  \"" << name << "\": [" << r.x << ", " << r.y << ", " << r.w << ", " << r.h << "],\n";
    };
    o << "{\n";
    rect("controls", controls);
    rect("main_view", main_view);
    rect("main_image", main_image);
    rect("grid_view", grid_view);
    rect("inspector", inspector);
    rect("error_view", error_view);
    rect("enlarged_tile", enlarged_tile);
    o << "  \"image_scale\": " << image_scale << ",\n  \"tiles\": [";
    for (size_t i = 0; i < tiles.size(); ++i)
        o << (i ? ",\n    " : "\n    ") << "{\"s\": " << tiles[i].s << ", \"t\": " << tiles[i].t << ", \"rect\": ["
          << tiles[i].rect.x << ", " << tiles[i].rect.y << ", " << tiles[i].rect.w << ", " << tiles[i].rect.h
          << "]}";
    o << "\n  ]\n}\n";
    return o.str();
}

bool Layout::pixel_to_screen(int px, int py, float& x, float& y) const {
    // ImGui floors the mouse position: aim at a whole screen pixel inside the image pixel.
    auto aim = [&](float origin, int p) {
        float v = std::floor(origin + (p + 0.5f) * image_scale);
        while (std::floor((v - origin) / image_scale) < p) v += 1;
        while (std::floor((v - origin) / image_scale) > p) v -= 1;
        return v;
    };
    x = aim(main_image.x, px);
    y = aim(main_image.y, py);
    return main_view.contains(x, y) && main_image.contains(x, y);
}

void ViewerUi::compute_layout() {
    const ImVec2 d = ImGui::GetIO().DisplaySize;
    const float cw = std::min(340.0f, std::floor(d.x * 0.24f));
    const float rw = d.x - cw, half = std::floor(rw * (1 - std::clamp(opt_.grid_share, 0.2f, 0.8f)));
    const float top = std::floor(d.y * 0.62f);
    layout_.controls = {0, 0, cw, d.y};
    layout_.main_view = {cw, 0, half, top};  // whole windows for now; contents below
    layout_.grid_view = {cw + half, 0, rw - half, top};
    layout_.inspector = {cw, top, half, d.y - top};
    layout_.error_view = {cw + half, top, rw - half, d.y - top};
}

// ---------------------------------------------------------------- the UI
ViewerUi::ViewerUi(Session& session, const RenderSettings& settings, const UiOptions& options)
    : session_(session), settings_(settings), opt_(options) {
    algos_ = Session::available_algorithms();
    for (size_t i = 0; i < algos_.size(); ++i)
        if (algos_[i] == settings_.algorithm) algo_index_ = int(i);
    heuristic_index_ = index_of(settings_.heuristic);
    engine_index_ = settings_.engine == Engine::Lesson ? 1 : 0;
    std::snprintf(save_prefix_, sizeof save_prefix_, "%s", opt_.save_prefix.c_str());
    std::snprintf(reference_path_, sizeof reference_path_, "%s", opt_.reference.c_str());
    main_tex_ = std::make_unique<Texture>();
    enlarged_tex_ = std::make_unique<Texture>();
    error_tex_ = std::make_unique<Texture>();
    error_tex_->filter(false);
    session_.request_tiles(opt_.tile_kind, -1, -1, 128);
    inspect_ = std::make_unique<InspectPanel>(session_.scene());
    inspect_->active = opt_.inspect;
}

void ViewerUi::frame_drawn() { inspect_->frame_drawn(); }

ViewerUi::~ViewerUi() = default;

std::string ViewerUi::take_screenshot_request() {
    std::string r;
    std::swap(r, screenshot_request_);
    return r;
}

void ViewerUi::apply_settings_change() {
    settings_.algorithm = algos_[algo_index_];
    settings_.heuristic = heuristic_of(heuristic_index_);
    settings_.engine = engine_index_ == 1 ? Engine::Lesson : Engine::Fast;
    session_.restart(settings_);
    inspect_->settings_changed(settings_);
}

void ViewerUi::pick_up_snapshot() {
    auto s = session_.snapshot();
    const bool display_changed = opt_.exposure + 1000 * opt_.tile_exposure != last_exposure_ || opt_.srgb != last_srgb_;
    if (s->serial == shown_serial_ && !display_changed) return;
    const bool new_data = s->serial != shown_serial_;
    shown_serial_ = s->serial;
    const bool keep_images = s->passes == 0 && snap_ && snap_->passes > 0 && s->error.empty();
    last_exposure_ = opt_.exposure + 1000 * opt_.tile_exposure;
    last_srgb_ = opt_.srgb;
    // While a restart has no pass yet, the old images stay on screen.
    if (keep_images && new_data) {
        auto merged = std::make_shared<Snapshot>(*s);
        merged->mean = snap_->mean;
        merged->tiles = snap_->tiles;
        merged->enlarged = snap_->enlarged;
        merged->enlarged_image = snap_->enlarged_image;
        merged->probe = snap_->probe;
        s = merged;
    }
    snap_ = s;
    if (snap_->mean.width > 0) main_tex_->upload(tonemap(snap_->mean, opt_.exposure, opt_.srgb), snap_->mean.width,
                                                 snap_->mean.height);
    const bool weights = snap_->tile_kind == TileKind::Weight;
    auto tile_pixels = [&](const Image& im) {
        return weights ? weight_map(im) : tonemap(im, opt_.exposure + opt_.tile_exposure, opt_.srgb);
    };
    while (tile_tex_.size() < snap_->tiles.size()) tile_tex_.push_back(std::make_unique<Texture>());
    for (size_t i = 0; i < snap_->tiles.size(); ++i) {
        const Image& im = snap_->tiles[i].image;
        if (im.width > 0) tile_tex_[i]->upload(tile_pixels(im), im.width, im.height);
    }
    if (snap_->enlarged >= 0 && snap_->enlarged_image.width > 0)
        enlarged_tex_->upload(tile_pixels(snap_->enlarged_image), snap_->enlarged_image.width,
                              snap_->enlarged_image.height);
    if (snap_->error_map.width > 0)
        error_tex_->upload(error_colours(snap_->error_map), snap_->error_map.width, snap_->error_map.height);
}

bool ViewerUi::settled() const {
    if (!snap_ || snap_->serial != session_.snapshot()->serial) return false;
    if (!snap_->has_strategies) return true;
    if (snap_->tile_kind != opt_.tile_kind) return false;
    if (sel_x_ >= 0 && (snap_->probe_x != sel_x_ || snap_->probe_y != sel_y_)) return false;
    if (enlarged_s_ >= 0 && (snap_->enlarged < 0 || snap_->tiles[snap_->enlarged].s != enlarged_s_ ||
                             snap_->tiles[snap_->enlarged].t != enlarged_t_))
        return false;
    return true;
}

void ViewerUi::frame() {
    const auto t0 = std::chrono::steady_clock::now();
    inspect_->frame_started();
    pick_up_snapshot();
    pick_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    compute_layout();
    controls_window();
    main_window();
    if (inspect_->active) {  // the sample's views instead of the grid, the pixel table and the error plot
        inspect_->side_window(layout_.grid_view);
        const Rect& a = layout_.inspector;
        inspect_->list_window({a.x, a.y, layout_.error_view.x + layout_.error_view.w - a.x, a.h});
    } else {
        grid_window();
        inspector_window();
        error_window();
    }
    frame_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void ViewerUi::controls_window() {
    place(layout_.controls);
    ImGui::Begin("edubpt viewer", nullptr, kPanel);
    const Scene& scene = session_.scene();
    ImGui::TextWrapped("%s", scene.source.c_str());
    ImGui::Text("%d x %d pixels", scene.camera.width, scene.camera.height);
    ImGui::Separator();

    ImGui::TextUnformatted("Rendering (changes restart)");
    std::string items;
    for (const auto& a : algos_) items += a + '\0';
    ImGui::PushItemWidth(-120);
    if (ImGui::Combo("algorithm", &algo_index_, items.c_str())) apply_settings_change();
    ImGui::BeginDisabled(!Session::algorithm_has_strategies(algos_[algo_index_]));
    if (ImGui::Combo("MIS heuristic", &heuristic_index_, kHeuristics, 3)) apply_settings_change();
    ImGui::EndDisabled();
    if (ImGui::Combo("engine", &engine_index_, "fast\0lesson\0")) apply_settings_change();
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("fast: the engine (lanes, rows, caches); lesson: the plain code\n"
                          "the chapters quote, one sample at a time. The same image to 1e-9.");
    if (ImGui::SliderInt("max path length", &settings_.max_path_length, 0, 12,
                         settings_.max_path_length == 0 ? "no limit" : "%d"))
        apply_settings_change();
    float focus = float(settings_.focus_distance), lens = float(settings_.lens_radius);
    if (ImGui::SliderFloat("focus distance", &focus, 20, 400, "%.1f")) {
        settings_.focus_distance = focus;
        apply_settings_change();
    }
    if (ImGui::SliderFloat("lens radius", &lens, 0, 15, lens == 0 ? "pinhole" : "%.2f")) {
        settings_.lens_radius = lens;
        apply_settings_change();
    }
    if (ImGui::Checkbox("keep brightness", &settings_.keep_brightness)) apply_settings_change();
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Scale the sensor's sensitivity with the lens area, so that\n"
                          "changing the aperture changes depth of field, not exposure.");
    int seed = int(settings_.seed);
    if (ImGui::InputInt("seed", &seed) && seed >= 0) {
        settings_.seed = std::uint64_t(seed);
        apply_settings_change();
    }
    ImGui::PopItemWidth();
    if (ImGui::Button(paused_ ? "Resume" : "Pause")) {
        paused_ = !paused_;
        session_.set_paused(paused_);
    }
    ImGui::SameLine();
    if (ImGui::Button("Reset")) session_.reset();
    ImGui::SameLine();
    ImGui::Checkbox("inspect one sample", &inspect_->active);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("A click on the image traces that pixel's sample with the lesson's BDPT\n"
                          "and shows its subpaths and every connection (s, t).");

    ImGui::Separator();
    ImGui::TextUnformatted("Display");
    ImGui::PushItemWidth(-120);
    float exposure = float(opt_.exposure);
    if (ImGui::SliderFloat("exposure", &exposure, -8, 8, "%+.1f EV")) opt_.exposure = exposure;
    float tile_exposure = float(opt_.tile_exposure);
    if (ImGui::SliderFloat("grid exposure", &tile_exposure, -4, 8, "%+.1f EV")) opt_.tile_exposure = tile_exposure;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("extra stops for the strategy tiles (not for the MIS weights)");
    int mode = opt_.srgb ? 0 : 1;
    if (ImGui::Combo("transfer", &mode, "sRGB\0gamma 2.2\0")) opt_.srgb = mode == 0;
    float zoom = float(opt_.zoom > 0 ? opt_.zoom : layout_.image_scale);
    if (ImGui::SliderFloat("zoom", &zoom, 0.1f, 16, "%.2fx", ImGuiSliderFlags_Logarithmic)) opt_.zoom = zoom;
    ImGui::PopItemWidth();
    if (ImGui::Button("Fit")) { opt_.zoom = 0; pan_x_ = pan_y_ = 0; }
    ImGui::SameLine();
    if (ImGui::Button("1:1")) { opt_.zoom = 1; pan_x_ = pan_y_ = 0; }
    ImGui::SameLine();
    ImGui::TextDisabled("(wheel: zoom, right drag: pan)");

    ImGui::Separator();
    ImGui::TextUnformatted("Save");
    ImGui::PushItemWidth(-1);
    ImGui::InputText("##prefix", save_prefix_, sizeof save_prefix_);
    ImGui::PopItemWidth();
    if (ImGui::Button("PNG")) save_image(".png");
    ImGui::SameLine();
    if (ImGui::Button("EXR")) save_image(".exr");
    ImGui::SameLine();
    if (ImGui::Button("Screenshot")) {
        char name[300];
        std::snprintf(name, sizeof name, "%s-window-%03d.png", save_prefix_, ++save_counter_);
        screenshot_request_ = name;
        status_ = std::string("screenshot: ") + name;
    }
    if (!status_.empty()) ImGui::TextWrapped("%s", status_.c_str());

    ImGui::Separator();
    if (snap_) {
        ImGui::Text("%lld samples per pixel%s", static_cast<long long>(snap_->passes),
                    snap_->done ? " (done)" : snap_->paused ? " (paused)" : "");
        ImGui::Text("%s%s/s (%s code)", format_rate(snap_->samples_per_second).c_str(), snap_->algorithm_unit.c_str(),
                    engine_name(snap_->settings.engine));
        ImGui::Text("rendering time %s", format_duration(snap_->seconds).c_str());
        ImGui::Text("snapshot %.1f ms", snap_->snapshot_ms);
        if (snap_->counters.rejected() > 0)
            ImGui::Text("rejected: %llu non-finite, %llu negative",
                        static_cast<unsigned long long>(snap_->counters.non_finite),
                        static_cast<unsigned long long>(snap_->counters.negative));
        if (!snap_->error.empty()) ImGui::TextColored({1, 0.4f, 0.3f, 1}, "%s", snap_->error.c_str());
    }
    ImGui::Text("interface: %.1f ms to build, %.0f frames/s", frame_ms_, ImGui::GetIO().Framerate);
    if (ImGui::Button("Quit")) quit_ = true;
    ImGui::End();
}

void ViewerUi::save_image(const std::string& ext) {
    if (!snap_ || snap_->passes == 0) {
        status_ = "nothing rendered yet";
        return;
    }
    char name[300];
    std::snprintf(name, sizeof name, "%s-%lldspp%s", save_prefix_, static_cast<long long>(snap_->passes),
                  ext.c_str());
    try {
        write_image(name, snap_->mean, ext == ".png" ? opt_.exposure : 0.0);
        status_ = std::string("wrote ") + name;
    } catch (const std::exception& e) {
        status_ = e.what();
    }
}

void ViewerUi::main_window() {
    place(layout_.main_view);
    ImGui::Begin("Image", nullptr, kPanel | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImVec2 avail = ImGui::GetContentRegionAvail();
    avail.x = std::max(avail.x, 1.0f);
    avail.y = std::max(avail.y, 1.0f);
    ImGui::InvisibleButton("##image", avail,
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                               ImGuiButtonFlags_MouseButtonMiddle);
    const Rect view{origin.x, origin.y, avail.x, avail.y};
    layout_.main_view = view;
    if (!snap_ || snap_->mean.width == 0) {
        ImGui::End();
        return;
    }
    const int w = snap_->mean.width, h = snap_->mean.height;
    const float fit = std::min(avail.x / w, avail.y / h);
    float scale = opt_.zoom > 0 ? float(opt_.zoom) : fit;
    ImGuiIO& io = ImGui::GetIO();
    auto top_left = [&](float sc) {
        return ImVec2{std::round(origin.x + (avail.x - w * sc) * 0.5f + float(pan_x_)),
                      std::round(origin.y + (avail.y - h * sc) * 0.5f + float(pan_y_))};
    };
    ImVec2 pos = top_left(scale);
    const bool hovered = ImGui::IsItemHovered();
    if (hovered && io.MouseWheel != 0) {  // zoom around the cursor
        const float u = (io.MousePos.x - pos.x) / scale, v = (io.MousePos.y - pos.y) / scale;
        const float next = std::clamp(scale * std::pow(1.25f, io.MouseWheel), 0.05f, 64.0f);
        opt_.zoom = next;
        const ImVec2 p0 = top_left(next);
        pan_x_ += (io.MousePos.x - u * next) - p0.x;
        pan_y_ += (io.MousePos.y - v * next) - p0.y;
        scale = next;
        pos = top_left(scale);
    }
    if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(ImGuiMouseButton_Right, 0) ||
                                  ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 0))) {
        pan_x_ += io.MouseDelta.x;
        pan_y_ += io.MouseDelta.y;
        pos = top_left(scale);
    }
    if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
        const int px = int(std::floor((io.MousePos.x - pos.x) / scale));
        const int py = int(std::floor((io.MousePos.y - pos.y) / scale));
        if (px >= 0 && py >= 0 && px < w && py < h) {
            sel_x_ = px;
            sel_y_ = py;
            session_.request_probe(px, py);
            if (inspect_->active) {
                inspect_->inspect(px, py, opt_.inspect_sample, settings_);
                inspect_->select(opt_.inspect_s, opt_.inspect_t);
            }
        }
    }
    layout_.main_image = {pos.x, pos.y, w * scale, h * scale};
    layout_.image_scale = scale;
    main_tex_->filter(scale >= 1);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->PushClipRect(origin, origin + avail, true);
    dl->AddImage(main_tex_->im(), pos, {pos.x + w * scale, pos.y + h * scale});
    if (sel_x_ >= 0) {  // the inspected pixel: a small open square
        const ImVec2 c{pos.x + (sel_x_ + 0.5f) * scale, pos.y + (sel_y_ + 0.5f) * scale};
        const float r = std::max(4.0f, scale);
        dl->AddRect({c.x - r - 1, c.y - r - 1}, {c.x + r + 1, c.y + r + 1}, IM_COL32(0, 0, 0, 255));
        dl->AddRect({c.x - r, c.y - r}, {c.x + r, c.y + r}, IM_COL32(255, 255, 0, 255));
    }
    inspect_->draw_overlay(dl, pos.x, pos.y, scale);
    dl->PopClipRect();
    if (hovered) {
        const int px = int(std::floor((io.MousePos.x - pos.x) / scale));
        const int py = int(std::floor((io.MousePos.y - pos.y) / scale));
        if (px >= 0 && py >= 0 && px < w && py < h)
            ImGui::SetTooltip("pixel (%d, %d)\n%s", px, py, rgb_text(snap_->mean.at(px, py)).c_str());
    }
    ImGui::End();
}

void ViewerUi::grid_window() {
    place(layout_.grid_view);
    ImGui::Begin("Strategies (s light vertices, t eye vertices)", nullptr,
                 kPanel | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
    int kind = int(opt_.tile_kind);
    bool changed = ImGui::RadioButton("weighted  w f/p", &kind, 0);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("unweighted  f/p", &kind, 1);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("MIS weight w", &kind, 2);
    opt_.tile_kind = TileKind(kind);
    layout_.tiles.clear();
    layout_.enlarged_tile = {};
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    layout_.grid_view = {origin.x, origin.y, avail.x, avail.y};
    if (!snap_ || !snap_->has_strategies || snap_->mean.width == 0) {
        ImGui::TextWrapped(Session::algorithm_has_strategies("bdpt")
                               ? "Per-strategy images come from the BDPT: choose algorithm bdpt."
                               : "Per-strategy images need the BDPT, which this build does not have yet.");
        if (changed) session_.request_tiles(opt_.tile_kind, enlarged_s_, enlarged_t_, 128);
        ImGui::End();
        return;
    }
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const float aspect = float(snap_->mean.height) / float(snap_->mean.width);
    if (enlarged_s_ >= 0) {
        if (ImGui::Button("Back to the grid")) enlarged_s_ = enlarged_t_ = -1;
        ImGui::SameLine();
        ImGui::Text("s = %d, t = %d: path length %d", enlarged_s_, enlarged_t_, enlarged_s_ + enlarged_t_ - 1);
        const ImVec2 o2 = ImGui::GetCursorScreenPos();
        const ImVec2 a2 = ImGui::GetContentRegionAvail();
        const float w = std::min(a2.x, a2.y / aspect), h = w * aspect;
        const ImVec2 p{std::round(o2.x + (a2.x - w) / 2), o2.y};
        ImGui::SetCursorScreenPos(p);
        if (ImGui::InvisibleButton("##enlarged", {std::max(w, 1.0f), std::max(h, 1.0f)})) enlarged_s_ = enlarged_t_ = -1;
        if (snap_->enlarged >= 0 && snap_->tiles[snap_->enlarged].s == enlarged_s_ &&
            snap_->tiles[snap_->enlarged].t == enlarged_t_)
            dl->AddImage(enlarged_tex_->im(), p, {p.x + w, p.y + h});
        layout_.enlarged_tile = {p.x, p.y, w, h};
    } else {
        const int K = std::max(1, snap_->max_length_shown);
        const float label_w = ImGui::CalcTextSize("k=00 ").x, head_h = ImGui::GetTextLineHeight() + 2;
        const float cell_w = (avail.x - label_w) / float(K + 2);
        const float cell_h = (avail.y - head_h) / float(K);
        const float tw = std::floor(std::min(cell_w - 2, (cell_h - 2) / aspect)), th = std::floor(tw * aspect);
        for (int s = 0; s <= K + 1; ++s) {
            char b[16];
            std::snprintf(b, sizeof b, "s=%d", s);
            dl->AddText({origin.x + label_w + s * cell_w + 2, origin.y}, IM_COL32(200, 200, 200, 255), b);
        }
        for (int k = 1; k <= K; ++k) {
            const float y = std::round(origin.y + head_h + (k - 1) * cell_h);
            char b[32];
            std::snprintf(b, sizeof b, "k=%d", k);
            dl->AddText({origin.x, y + th / 2 - 6}, IM_COL32(200, 200, 200, 255), b);
            for (int s = 0; s <= k + 1; ++s) {
                const int t = k + 1 - s;
                int index = -1;
                for (size_t i = 0; i < snap_->tiles.size(); ++i)
                    if (snap_->tiles[i].s == s && snap_->tiles[i].t == t) index = int(i);
                const ImVec2 p{std::round(origin.x + label_w + s * cell_w), y};
                ImGui::SetCursorScreenPos(p);
                ImGui::PushID(k * 100 + s);
                if (ImGui::InvisibleButton("##tile", {std::max(tw, 1.0f), std::max(th, 1.0f)})) {
                    enlarged_s_ = s;
                    enlarged_t_ = t;
                }
                ImGui::PopID();
                if (index >= 0 && snap_->tiles[index].image.width > 0)
                    dl->AddImage(tile_tex_[index]->im(), p, {p.x + tw, p.y + th});
                else
                    dl->AddRectFilled(p, {p.x + tw, p.y + th}, IM_COL32(40, 40, 40, 255));
                std::snprintf(b, sizeof b, "%d,%d", s, t);
                const ImVec2 ts = ImGui::CalcTextSize(b);
                dl->AddRectFilled(p, {p.x + ts.x + 4, p.y + ts.y + 2}, IM_COL32(0, 0, 0, 170));
                dl->AddText({p.x + 2, p.y + 1}, IM_COL32(255, 255, 255, 255), b);
                if (ImGui::IsItemHovered())
                    ImGui::SetTooltip("s = %d light vertices, t = %d eye vertices\npath length %d\nclick to enlarge",
                                      s, t, k);
                layout_.tiles.push_back({s, t, {p.x, p.y, tw, th}});
            }
        }
    }
    session_.request_tiles(opt_.tile_kind, enlarged_s_, enlarged_t_,
                           int(layout_.tiles.empty() ? 128 : layout_.tiles.front().rect.w));
    ImGui::End();
}

std::string ViewerUi::pixel_table_csv() const {
    std::ostringstream o;
    o.precision(17);
    o << "# pixel," << sel_x_ << "," << sel_y_ << "\n";
    if (snap_) {
        o << "# passes," << snap_->passes << "\n";
        if (sel_x_ >= 0 && sel_x_ < snap_->mean.width && sel_y_ >= 0 && sel_y_ < snap_->mean.height) {
            const Vec3& v = snap_->mean.at(sel_x_, sel_y_);
            o << "# image," << v.x << "," << v.y << "," << v.z << "\n";
        }
    }
    o << "s,t,length,weighted_r,weighted_g,weighted_b,unweighted_r,unweighted_g,unweighted_b,weight\n";
    if (snap_ && snap_->probe_x == sel_x_ && snap_->probe_y == sel_y_)
        for (const StrategyPixel& p : snap_->probe)
            o << p.s << "," << p.t << "," << (p.s + p.t - 1) << "," << p.weighted.x << "," << p.weighted.y << ","
              << p.weighted.z << "," << p.unweighted.x << "," << p.unweighted.y << "," << p.unweighted.z << ","
              << p.weight << "\n";
    if (snap_ && snap_->has_strategies && snap_->probe_x == sel_x_ && snap_->probe_y == sel_y_)
        o << "# longer," << snap_->probe_longer.x << "," << snap_->probe_longer.y << "," << snap_->probe_longer.z
          << "\n";
    return o.str();
}

void ViewerUi::inspector_window() {
    place(layout_.inspector);
    ImGui::Begin("Pixel", nullptr, kPanel);
    if (!snap_ || sel_x_ < 0 || sel_x_ >= snap_->mean.width || sel_y_ >= snap_->mean.height) {
        ImGui::TextWrapped("Click a pixel of the image: this panel shows what every strategy adds to it.");
        ImGui::End();
        return;
    }
    ImGui::Text("pixel (%d, %d): %s", sel_x_, sel_y_, rgb_text(snap_->mean.at(sel_x_, sel_y_)).c_str());
    ImGui::SameLine();
    ImGui::Checkbox("hide strategies that add nothing", &hide_zero_rows_);
    if (!snap_->has_strategies) {
        ImGui::TextWrapped("Per-strategy values need the BDPT.");
        ImGui::End();
        return;
    }
    if (snap_->probe_x != sel_x_ || snap_->probe_y != sel_y_) {
        ImGui::TextUnformatted("reading the strategies ...");
        ImGui::End();
        return;
    }
    std::vector<StrategyPixel> rows;
    for (const StrategyPixel& p : snap_->probe)
        if (!hide_zero_rows_ || !is_black(p.weighted) || !is_black(p.unweighted)) rows.push_back(p);
    std::stable_sort(rows.begin(), rows.end(), [](const StrategyPixel& a, const StrategyPixel& b) {
        return a.s + a.t != b.s + b.t ? a.s + a.t < b.s + b.t : a.s < b.s;
    });
    const float avail_h = ImGui::GetContentRegionAvail().y;
    const float chart_h = std::max(60.0f, avail_h * 0.32f);
    Vec3 sum;
    if (ImGui::BeginTable("strategies", 6,
                          ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_ScrollY |
                              ImGuiTableFlags_SizingStretchProp,
                          {0, avail_h - chart_h - 8})) {
        ImGui::TableSetupScrollFreeze(0, 1);
        ImGui::TableSetupColumn("s", ImGuiTableColumnFlags_WidthFixed);
        ImGui::TableSetupColumn("t", ImGuiTableColumnFlags_WidthFixed);
        ImGui::TableSetupColumn("k", ImGuiTableColumnFlags_WidthFixed);
        ImGui::TableSetupColumn("weighted (RGB)");
        ImGui::TableSetupColumn("unweighted (RGB)");
        ImGui::TableSetupColumn("mean w", ImGuiTableColumnFlags_WidthFixed);
        ImGui::TableHeadersRow();
        for (const StrategyPixel& p : rows) {
            sum += p.weighted;
            ImGui::TableNextRow();
            ImGui::TableNextColumn(); ImGui::Text("%d", p.s);
            ImGui::TableNextColumn(); ImGui::Text("%d", p.t);
            ImGui::TableNextColumn(); ImGui::Text("%d", p.s + p.t - 1);
            ImGui::TableNextColumn(); ImGui::TextUnformatted(rgb_text(p.weighted).c_str());
            ImGui::TableNextColumn(); ImGui::TextUnformatted(rgb_text(p.unweighted).c_str());
            ImGui::TableNextColumn(); ImGui::Text("%.3f", p.weight);
        }
        if (!is_black(snap_->probe_longer)) {
            sum += snap_->probe_longer;
            ImGui::TableNextRow();
            ImGui::TableNextColumn(); ImGui::TextUnformatted("longer");
            ImGui::TableNextColumn();
            ImGui::TableNextColumn(); ImGui::Text(">%d", snap_->max_length_shown);
            ImGui::TableNextColumn(); ImGui::TextUnformatted(rgb_text(snap_->probe_longer).c_str());
        }
        ImGui::TableNextRow();
        ImGui::TableNextColumn(); ImGui::TextUnformatted("sum");
        ImGui::TableNextColumn();
        ImGui::TableNextColumn();
        ImGui::TableNextColumn(); ImGui::TextUnformatted(rgb_text(sum).c_str());
        ImGui::EndTable();
    }
    // Bar chart: luminance of each strategy's weighted contribution, and its mean weight.
    std::vector<float> contrib, weights;
    for (const StrategyPixel& p : rows) {
        contrib.push_back(float(luminance(p.weighted)));
        weights.push_back(float(p.weight));
    }
    const float bw = (ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x) * 0.5f;
    ImGui::PlotHistogram("##contrib", contrib.data(), int(contrib.size()), 0, "weighted (luminance)", 0, FLT_MAX,
                         {bw, chart_h - 4});
    if (ImGui::IsItemHovered() && !rows.empty()) {
        const float u = (ImGui::GetIO().MousePos.x - ImGui::GetItemRectMin().x) / ImGui::GetItemRectSize().x;
        const int i = std::clamp(int(u * rows.size()), 0, int(rows.size()) - 1);
        ImGui::SetTooltip("s = %d, t = %d: %.4g", rows[i].s, rows[i].t, contrib[i]);
    }
    ImGui::SameLine();
    ImGui::PlotHistogram("##weights", weights.data(), int(weights.size()), 0, "mean MIS weight", 0, 1,
                         {bw, chart_h - 4});
    if (ImGui::IsItemHovered() && !rows.empty()) {
        const float u = (ImGui::GetIO().MousePos.x - ImGui::GetItemRectMin().x) / ImGui::GetItemRectSize().x;
        const int i = std::clamp(int(u * rows.size()), 0, int(rows.size()) - 1);
        ImGui::SetTooltip("s = %d, t = %d: %.3f", rows[i].s, rows[i].t, weights[i]);
    }
    ImGui::End();
}

void ViewerUi::error_window() {
    place(layout_.error_view);
    ImGui::Begin("Error against a reference", nullptr, kPanel);
    ImGui::PushItemWidth(-70);
    ImGui::InputText("##reference", reference_path_, sizeof reference_path_);
    ImGui::PopItemWidth();
    ImGui::SameLine();
    if (ImGui::Button("Load")) {
        try {
            session_.set_reference(reference_path_);
            status_ = std::string("reference: ") + reference_path_;
        } catch (const std::exception& e) {
            status_ = e.what();
        }
    }
    if (!snap_ || !snap_->has_reference) {
        ImGui::TextWrapped("Load a reference image (PFM or EXR of the same size, e.g. a long render of "
                           "`edubpt render`) to plot relMSE and RMSE against time.");
        ImGui::End();
        return;
    }
    const auto& hist = snap_->error_history;
    if (!hist.empty())
        ImGui::Text("relMSE %.4g   RMSE %.4g   (%lld spp)", hist.back().relmse, hist.back().rmse,
                    static_cast<long long>(hist.back().passes));
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float map_w = snap_->error_map.width > 0
                            ? std::min(avail.x * 0.45f, avail.y * snap_->error_map.width / snap_->error_map.height)
                            : 0;
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const ImVec2 size{avail.x - map_w - 8, avail.y};
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(p0, p0 + size, IM_COL32(20, 20, 24, 255));
    // Log-log axes: error against rendering time.
    if (hist.size() >= 1) {
        double tmin = 1e300, tmax = 0, emin = 1e300, emax = 0;
        for (const auto& e : hist) {
            const double t = std::max(e.seconds, 1e-3);
            tmin = std::min(tmin, t); tmax = std::max(tmax, t);
            for (double v : {e.relmse, e.rmse})
                if (v > 0) { emin = std::min(emin, v); emax = std::max(emax, v); }
        }
        if (emax > 0) {
            const double lt0 = std::floor(std::log10(tmin)), lt1 = std::max(lt0 + 1, std::ceil(std::log10(tmax)));
            const double le0 = std::floor(std::log10(emin)), le1 = std::max(le0 + 1, std::ceil(std::log10(emax)));
            const float left = 44, bottom = 20;
            auto X = [&](double t) { return p0.x + left + float((std::log10(std::max(t, 1e-3)) - lt0) / (lt1 - lt0)) * (size.x - left - 6); };
            auto Y = [&](double e) { return p0.y + 4 + float(1 - (std::log10(e) - le0) / (le1 - le0)) * (size.y - bottom - 8); };
            char b[32];
            for (double l = le0; l <= le1; ++l) {
                dl->AddLine({p0.x + left, Y(std::pow(10, l))}, {p0.x + size.x - 6, Y(std::pow(10, l))}, IM_COL32(60, 60, 70, 255));
                std::snprintf(b, sizeof b, "1e%d", int(l));
                dl->AddText({p0.x + 2, Y(std::pow(10, l)) - 7}, IM_COL32(170, 170, 170, 255), b);
            }
            for (double l = lt0; l <= lt1; ++l) {
                dl->AddLine({X(std::pow(10, l)), p0.y + 4}, {X(std::pow(10, l)), p0.y + size.y - bottom}, IM_COL32(60, 60, 70, 255));
                std::snprintf(b, sizeof b, "%gs", std::pow(10, l));
                dl->AddText({X(std::pow(10, l)) - 8, p0.y + size.y - bottom + 2}, IM_COL32(170, 170, 170, 255), b);
            }
            const ImU32 colours[2] = {IM_COL32(255, 170, 60, 255), IM_COL32(90, 200, 255, 255)};
            for (int series = 0; series < 2; ++series) {
                std::vector<ImVec2> pts;
                for (const auto& e : hist) {
                    const double v = series == 0 ? e.relmse : e.rmse;
                    if (v > 0) pts.push_back({X(e.seconds), Y(v)});
                }
                if (pts.size() >= 2) dl->AddPolyline(pts.data(), int(pts.size()), colours[series], 0, 2);
                else if (pts.size() == 1) dl->AddCircleFilled(pts[0], 3, colours[series]);
            }
            dl->AddText({p0.x + left + 6, p0.y + 6}, colours[0], "relMSE");
            dl->AddText({p0.x + left + 70, p0.y + 6}, colours[1], "RMSE");
        }
    }
    ImGui::Dummy(size);
    if (map_w > 0) {
        ImGui::SameLine();
        const ImVec2 q = ImGui::GetCursorScreenPos();
        const float mh = map_w * snap_->error_map.height / snap_->error_map.width;
        ImGui::Image(error_tex_->im(), {map_w, mh});
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("relative squared error per pixel\nlog scale: 1e-4 (dark) to 10 (bright)");
        (void)q;
    }
    ImGui::End();
}

}  // namespace edubpt::viewer
