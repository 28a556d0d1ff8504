// Chapter "bdpt" (MISの重み計算, lecture Part 6): the MIS weight of a strategy
// for a complete path, from the area pdfs of its vertices. The lesson's BDPT
// calls it for every connection; the engine caches its recurrence instead and
// is tested against it (tests/test_engine.cpp).
#include <cmath>
#include <vector>

#include "bdpt/bdpt.h"
#include "core/material.h"
#include "probability/pdf_conversion.h"

namespace edubpt {

// ---------------------------------------------------------------------------
// MIS weights (lecture Part 6)

// ANCHOR: strategy_possible
// Strategy s can make the path unless its connection touches a mirror or glass
// vertex, whose delta BSDF is zero in the connection's given direction (lecture
// Part 6, スペキュラ処理).
bool strategy_possible(const PathPdfs& pdfs, int s) {
    // Strategy s connects z_{s-1} with z_s; s = 0 and s = k + 1 connect nothing.
    const int k = pdfs.length();
    if (s <= 0 || s >= k + 1) return true;
    return !pdfs.specular[s - 1] && !pdfs.specular[s];
}
// ANCHOR_END: strategy_possible

// p_i of every strategy i = 0 .. k+1 written out (lecture Part 6): the product of
// the light side's pdfs of z_0 .. z_{i-1} and the eye side's of z_i .. z_k; 0 where
// the strategy cannot make the path. The worked example and the inspector show
// these; mis_weight itself never multiplies them (it takes their ratios).
std::vector<double> strategy_pdfs(const PathPdfs& pdfs) {
    const int k = pdfs.length();
    std::vector<double> p(k + 2, 0.0);
    for (int i = 0; i <= k + 1; ++i) {
        if (!strategy_possible(pdfs, i)) continue;
        double product = 1.0;
        for (int j = 0; j < i; ++j) product *= pdfs.light[j];
        for (int j = i; j <= k; ++j) product *= pdfs.eye[j];
        p[i] = product;
    }
    return p;
}

// ANCHOR: mis_weight
// The weight of strategy s by the ratio recurrence (lecture Part 6,
// MISの重みの効率的計算): no products, O(k) for a path of k segments.
double mis_weight(const PathPdfs& pdfs, int s, Heuristic h) {
    const int k = pdfs.length();
    const double* light = pdfs.light.data();
    const double* eye = pdfs.eye.data();
    // r_i = p_i / p_s. Going from i + 1 to i moves z_i from the light subpath to
    // the eye subpath: r_i = r_{i+1} * eye[i] / light[i]. Going from i to i + 1
    // moves it back: r_{i+1} = r_i * light[i] / eye[i]. The denominators are pdfs
    // of vertices this sample really made, so they are never 0.
    double sum = 1.0;  // the term of strategy s itself
    double r = 1.0;
    for (int i = s - 1; i >= 0; --i) {
        r *= eye[i] / light[i];
        if (strategy_possible(pdfs, i)) sum += heuristic_term(h, r);
    }
    r = 1.0;
    for (int i = s; i <= k; ++i) {
        r *= light[i] / eye[i];
        if (strategy_possible(pdfs, i + 1)) sum += heuristic_term(h, r);
    }
    return 1.0 / sum;
}
// ANCHOR_END: mis_weight

// ANCHOR: mis_weight_explicit
// The weight of strategy s the plain way (lecture Part 6, MISの重み計算): p_i of
// every split i as its product of area pdfs, then heuristic_weight (lecture
// 1.5). O(k^2); the tests hold mis_weight to it.
double mis_weight_explicit(const PathPdfs& pdfs, int s, Heuristic h) {
    const int k = pdfs.length();
    // log p_i, so that a long path's product of k + 1 small pdfs (and its square
    // in the power heuristic) does not underflow; the weights do not change when
    // every p_i is divided by the same number, here the largest.
    std::vector<double> log_p(k + 2, -INFINITY);
    double largest = -INFINITY;
    for (int i = 0; i <= k + 1; ++i) {
        if (!strategy_possible(pdfs, i)) continue;  // p_i = 0
        double sum = 0;
        for (int j = 0; j < i; ++j) sum += std::log(pdfs.light[j]);
        for (int j = i; j <= k; ++j) sum += std::log(pdfs.eye[j]);
        log_p[i] = sum;
        largest = std::max(largest, sum);
    }
    if (largest == -INFINITY) return 0.0;  // no strategy can make this path
    std::vector<double> p(k + 2, 0.0);
    for (int i = 0; i <= k + 1; ++i) p[i] = std::exp(log_p[i] - largest);
    return heuristic_weight(h, p, static_cast<std::size_t>(s));
}
// ANCHOR_END: mis_weight_explicit

// ---------------------------------------------------------------------------
// Densities of single vertices

namespace {

// Solid-angle pdf of leaving a surface towards wi when it was reached from wo;
// for a specular surface, the probability of its discrete choice (lecture Part 5).
double surface_pdf_w(const Sphere& sphere, const Vec3& n, const Vec3& wo, const Vec3& wi) {
    switch (sphere.material) {
    case Material::Diffuse: return diffuse_pdf_w(n, wo, wi);
    case Material::Mirror: return 1.0;
    case Material::Glass: return glass_choice_probability(sphere, n, wo, wi);
    }
    return 0.0;
}

}  // namespace

bool is_specular_point(const Scene& scene, const PathPoint& z) {
    return z.role == VertexRole::Surface && scene.spheres[z.sphere].is_specular();
}

// ANCHOR: pdf_area
// The original's calc_pdf_A(vs, prev_from, from, next): the area density with
// which the subpath at `from` (reached from `prev`) makes the vertex `to`. The
// direction pdf at `from` is the sensor's for the lens (whole-sensor density, see
// the chapter), the cosine for a light, the BSDF's for a surface times q of
// `from`, the roulette the subpath plays on leaving it; then to_area_pdf moves
// it to `to`. No light path can reach a pinhole.
double pdf_area(const Scene& scene, const Camera& camera, const PathPoint& from,
                const PathPoint* prev, const PathPoint& to) {
    if (to.role == VertexRole::Lens && camera.is_pinhole()) return 0.0;
    double pdf_w = 0;
    switch (from.role) {
    case VertexRole::Lens: {
        const auto proj = camera.project(from.p, to.p);
        if (!proj) return 0.0;  // not imaged on the sensor
        pdf_w = camera.direction_pdf_w(*proj, 1.0 / camera.sensor_area());
        break;
    }
    case VertexRole::Light: {
        const Sphere& light = scene.spheres[from.sphere];
        pdf_w = cosine_hemisphere_pdf_w(glm::dot(glm::normalize(to.p - from.p), emitting_normal(light, from.n)));
        break;
    }
    case VertexRole::Surface: {
        const Sphere& surface = scene.spheres[from.sphere];
        pdf_w = surface_pdf_w(surface, from.n, glm::normalize(prev->p - from.p), glm::normalize(to.p - from.p)) *
                roulette_probability(scene, surface);
        break;
    }
    }
    return to_area_pdf(pdf_w, from.p, to.p, to.n);
}
// ANCHOR_END: pdf_area

// ANCHOR: path_pdfs
// Both area pdfs of every vertex of z (lecture Part 6): light[i] as z_{i-1}
// makes z_i, eye[i] as z_{i+1} makes it; at the ends the light's position pdf
// and the lens pdf. Written into `out`, whose arrays keep their memory.
void path_pdfs(const Scene& scene, const Camera& camera, const LightSampler& lights,
               const std::vector<PathPoint>& z, PathPdfs& out) {
    const int k = static_cast<int>(z.size()) - 1;
    out.light.resize(k + 1);
    out.eye.resize(k + 1);
    out.specular.resize(k + 1);
    out.light[0] = lights.position_pdf_a(z[0].sphere);
    for (int i = 1; i <= k; ++i)
        out.light[i] = pdf_area(scene, camera, z[i - 1], i >= 2 ? &z[i - 2] : nullptr, z[i]);
    out.eye[k] = camera.lens_pdf_a();
    for (int i = k - 1; i >= 0; --i)
        out.eye[i] = pdf_area(scene, camera, z[i + 1], i + 2 <= k ? &z[i + 2] : nullptr, z[i]);
    for (int i = 0; i <= k; ++i) out.specular[i] = is_specular_point(scene, z[i]);
}
// ANCHOR_END: path_pdfs

PathPdfs path_pdfs(const Scene& scene, const Camera& camera, const LightSampler& lights,
                   const std::vector<PathPoint>& z) {
    PathPdfs out;
    path_pdfs(scene, camera, lights, z, out);
    return out;
}

}  // namespace edubpt
