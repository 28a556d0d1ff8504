#include "light_tracing/light_tracer.h"

#include "core/material.h"
#include "probability/pdf_conversion.h"

namespace edubpt {

LightSampler::LightSampler(const Scene& scene) : scene_(scene), probability_(scene.spheres.size(), 0.0) {
    double total = 0;
    for (int i : scene.emitters) {
        const Sphere& s = scene.spheres[i];
        const double power = kPi * 4.0 * kPi * s.radius * s.radius * luminance(s.emission);
        if (!(power > 0)) continue;
        emitters_.push_back(i);
        total += power;
        cdf_.push_back(total);
    }
    for (std::size_t j = 0; j < emitters_.size(); ++j) {
        cdf_[j] /= total;
        const double below = j == 0 ? 0.0 : cdf_[j - 1];
        probability_[emitters_[j]] = cdf_[j] - below;
    }
    if (!cdf_.empty()) cdf_.back() = 1.0;
}

int LightSampler::choose(double u) const {
    for (std::size_t j = 0; j + 1 < emitters_.size(); ++j)
        if (u < cdf_[j]) return emitters_[j];
    return emitters_.back();
}

double LightSampler::probability(int sphere) const {
    return sphere >= 0 && sphere < static_cast<int>(probability_.size()) ? probability_[sphere] : 0.0;
}

double LightSampler::position_pdf_a(int sphere) const {
    const double r = scene_.spheres[sphere].radius;
    return probability(sphere) / (4.0 * kPi * r * r);
}

// ANCHOR: sample_light_point
LightPoint sample_light_point(const Scene& scene, const LightSampler& lights, Rng& rng) {
    LightPoint y;
    y.sphere = lights.choose(rng.uniform());
    const Sphere& s = scene.spheres[y.sphere];
    const auto [u1, u2] = rng.uniform2();
    y.n = sample_uniform_sphere(u1, u2);  // uniform on the sphere
    y.p = s.center + y.n * s.radius;
    y.n_emit = emitting_normal(s, y.n);
    y.pdf_a = lights.position_pdf_a(y.sphere);  // choice * 1 / (4 pi R^2)
    return y;
}
// ANCHOR_END: sample_light_point

// ANCHOR: start_light_subpath
LightSubpathStart start_light_subpath(const Scene& scene, const LightSampler& lights, Rng& rng) {
    LightSubpathStart start;
    rng.begin_light_subpath();  // a stratified sampler's own dimensions (chapter 10)
    start.y0 = sample_light_point(scene, lights, rng);
    const auto [u1, u2] = rng.uniform2();
    const Vec3 local = sample_cosine_hemisphere(u1, u2);
    start.dir = Frame(start.y0.n_emit).to_world(local);
    start.pdf_w = cosine_hemisphere_pdf_w(local.z);
    // Le cos / (p_A(y0) cos / pi): the cosines cancel.
    start.throughput = scene.spheres[start.y0.sphere].emission * (kPi / start.y0.pdf_a);
    return start;
}
// ANCHOR_END: start_light_subpath

// ANCHOR: scatter_light_subpath
// The light subpath goes on from `hit`: Russian roulette (lecture 1.1), then the
// next direction from the surface, carrying the adjoint (no eta^2 at a
// refraction). Updates dir and beta; false when the subpath ends.
bool scatter_light_subpath(const Scene& scene, const Hit& hit, Vec3& dir, Vec3& beta, Rng& rng) {
    const Sphere& s = scene.spheres[hit.sphere];
    if (!roulette_step(roulette_probability(scene, s), rng, beta)) return false;
    const auto [u1, u2] = rng.uniform2();
    const double u3 = rng.uniform();
    const BsdfSample bs = sample_bsdf(s, hit.normal, -dir, u1, u2, u3, SubpathKind::Light);
    beta *= bs.weight;
    dir = bs.wi;
    return !is_black(beta);
}
// ANCHOR_END: scatter_light_subpath

// ANCHOR: light_trace_lens_hits
Vec3 light_trace_lens_hits(const Scene& scene, const Camera& camera, const LightSampler& lights,
                           SampleContext& ctx) {
    if (lights.empty()) return {};
    const double n_subpaths = camera.pixel_count();  // light subpaths per pass
    const int max_length = scene.render.max_path_length;
    const LightSubpathStart start = start_light_subpath(scene, lights, ctx.rng);
    Vec3 dir = start.dir;
    Vec3 beta = start.throughput;
    Vec3 origin = start.y0.p;
    int from = start.y0.sphere;
    for (int segments = 1;; ++segments) {
        ++ctx.counters.rays;
        const auto hit = scene.intersect(origin, dir, from);
        // The lens is transparent: a segment that crosses it from the front
        // scores (t = 0), and the path goes on as if it were not there.
        if (const auto x0 = camera.intersect_lens(origin, dir, hit ? hit->t : INFINITY)) {
            if (const auto proj = camera.project(*x0, origin)) {
                // beta already holds f cos / p_w, i.e. G / p_A(x0): only W' is left.
                const Vec3 c = beta * (camera.importance(*proj) / n_subpaths);
                if (accept_contribution(c, ctx.counters)) ctx.splats.add(proj->px, proj->py, c);
            }
        }
        if (!hit) break;
        if (max_length > 0 && segments >= max_length) break;
        if (!scatter_light_subpath(scene, *hit, dir, beta, ctx.rng)) break;
        origin = hit->position;
        from = hit->sphere;
    }
    return {};
}
// ANCHOR_END: light_trace_lens_hits

// ANCHOR: light_trace_connect
Vec3 light_trace_connect(const Scene& scene, const Camera& camera, const LightSampler& lights,
                         SampleContext& ctx) {
    if (lights.empty()) return {};
    const double n_subpaths = camera.pixel_count();
    const int max_length = scene.render.max_path_length;
    const Vec3 x0 = camera.sample_lens(ctx.rng);  // one lens point per light subpath
    if (!camera.is_pinhole()) ++ctx.counters.lens_samples;
    const double beta_x0 = 1.0 / camera.lens_pdf_a();

    // Strategy t = 1 at light vertex y (normal n, on sphere `sphere`), whose
    // throughput is beta and whose "BSDF" towards x0 is f.
    auto connect = [&](const Vec3& y, const Vec3& n, int sphere, const Vec3& beta, auto&& f_towards) {
        const auto proj = camera.project(x0, y);
        if (!proj) return;  // not imaged on the sensor
        const Vec3 f = f_towards(glm::normalize(x0 - y));
        if (is_black(f)) return;
        const double g = geometry_factor(y, n, x0, camera.axis());
        const Vec3 c = beta * f * (g * camera.importance(*proj) * beta_x0 / n_subpaths);
        if (is_black(c)) return;
        ++ctx.counters.rays;
        ++ctx.counters.shadow_rays;
        if (!scene.visible(y, sphere, x0, -1)) return;
        if (accept_contribution(c, ctx.counters)) ctx.splats.add(proj->px, proj->py, c);
    };

    const LightSubpathStart start = start_light_subpath(scene, lights, ctx.rng);
    const LightPoint& y0 = start.y0;
    const Sphere& e = scene.spheres[y0.sphere];
    const Vec3 beta0 = Vec3(1.0 / y0.pdf_a);
    connect(y0.p, y0.n, y0.sphere, beta0, [&](const Vec3& w) { return emitted_radiance(e, y0.n, w); });

    Vec3 dir = start.dir;
    Vec3 beta = start.throughput;
    Vec3 origin = y0.p;
    int from = y0.sphere;
    for (int segments = 1; max_length == 0 || segments < max_length; ++segments) {
        ++ctx.counters.rays;
        const auto hit = scene.intersect(origin, dir, from);
        if (!hit) break;
        const Sphere& s = scene.spheres[hit->sphere];
        const Vec3 wo = -dir;
        if (!s.is_specular())  // a specular vertex cannot be connected
            connect(hit->position, hit->normal, hit->sphere, beta,
                    [&](const Vec3& w) { return diffuse_f(s, hit->normal, wo, w); });
        if (!scatter_light_subpath(scene, *hit, dir, beta, ctx.rng)) break;
        origin = hit->position;
        from = hit->sphere;
    }
    return {};
}
// ANCHOR_END: light_trace_connect

}  // namespace edubpt
