#include "app/algorithms.h"

#include <stdexcept>

#include <memory>

#include "bdpt/bdpt.h"
#include "light_tracing/light_tracer.h"
#include "engine/bdpt_engine.h"
#include "engine/four_paths.h"
#include "path_tracing/path_tracer.h"

namespace edubpt {

const std::vector<AlgorithmInfo>& algorithms() {
    static const std::vector<AlgorithmInfo> list = {
        {"pt", "path tracing from the camera (chapter path_tracing)", "paths"},
        {"lt", "light tracing, paths that cross the lens (t = 0; chapter light_tracing)", "light paths"},
        {"lt-connect", "light tracing, every light vertex connected to the lens (t = 1)", "light paths"},
        {"bdpt", "bidirectional path tracing, all (s, t) with MIS (chapter bdpt; --heuristic)", "samples"},
    };
    return list;
}

const AlgorithmInfo* find_algorithm(const std::string& name) {
    for (const auto& a : algorithms())
        if (a.name == name) return &a;
    return nullptr;
}

PixelEstimator make_estimator(const std::string& name, const Scene& scene, const Camera& camera,
                              const AlgorithmOptions& options) {
    if (name == "pt") {
        PixelEstimator::One one = [&scene, &camera](int px, int py, SampleContext& ctx) {
            return path_trace_pixel(scene, camera, px, py, ctx);
        };
        if (options.code == CodePath::Lesson) return PixelEstimator(one, {});  // one path at a time
        auto lanes = std::make_shared<const SceneLanes>(scene);
        return PixelEstimator(one, [lanes, &camera](RowContext& row, Vec3* out) {
            path_trace_row(*lanes, camera, row, out);  // the engine: four paths in flight
        });
    }
    if (name == "lt" || name == "lt-connect") {
        auto lights = std::make_shared<LightSampler>(scene);
        if (name == "lt")
            return [&scene, &camera, lights](int, int, SampleContext& ctx) {
                return light_trace_lens_hits(scene, camera, *lights, ctx);
            };
        return [&scene, &camera, lights](int, int, SampleContext& ctx) {
            return light_trace_connect(scene, camera, *lights, ctx);
        };
    }
    if (name == "bdpt") {
        BdptSettings settings;
        settings.heuristic = options.heuristic;
        auto bc = std::make_shared<BdptContext>(scene, camera, settings);
        PixelEstimator estimator = bdpt_estimator(*bc, options.code);
        // The estimator holds bc by reference: keep it alive with the estimator.
        return PixelEstimator([bc, estimator](int px, int py, SampleContext& ctx) { return estimator(px, py, ctx); },
                              estimator.row() ? PixelEstimator::Row([bc, estimator](RowContext& row, Vec3* out) {
                                  estimator.row()(row, out);
                              })
                                              : PixelEstimator::Row());
    }
    throw std::invalid_argument("unknown algorithm \"" + name + "\"");
}

PixelEstimator bdpt_estimator(const BdptContext& bc, CodePath code) {
    if (code == CodePath::Lesson)
        return [&bc](int px, int py, SampleContext& ctx) { return bdpt_lesson_pixel(bc, px, py, ctx); };
    return bdpt_engine_estimator(bc);
}

std::vector<std::string> describe_effects(const Scene& scene) {
    std::vector<std::string> lines;
    const CameraSettings& c = scene.camera;
    if (c.lens_radius > 0)
        lines.push_back("simulating depth of field: thin lens of radius " + std::to_string(c.lens_radius) +
                        ", in focus at " + std::to_string(c.lens_to_object_plane) + " in front of the lens");
    else
        lines.push_back("pinhole camera: no depth of field, no lens sampling");
    std::string specular;
    for (const Sphere& s : scene.spheres)
        if (s.is_specular()) {
            const std::string kind = s.material == Material::Mirror ? "mirror" : "glass";
            if (specular.find(kind) == std::string::npos) specular += (specular.empty() ? "" : ", ") + kind;
        }
    if (!specular.empty())
        lines.push_back("simulating specular transport (" + specular + "): caustics through it come from light-side strategies");
    else
        lines.push_back("no specular surface: specular handling is skipped");
    lines.push_back("vignetting: the cos^4 fall-off of the sensor is part of the camera model");
    if (scene.render.russian_roulette)
        lines.push_back(std::string("path termination: Russian roulette") +
                        (scene.render.max_path_length > 0
                             ? " and at most " + std::to_string(scene.render.max_path_length) + " segments (biased)"
                             : " (unbiased)"));
    else
        lines.push_back("path termination: fixed maximum of " + std::to_string(scene.render.max_path_length) +
                        " segments (biased)");
    return lines;
}

}  // namespace edubpt
