// The inspection's two drawings (src/bdpt/inspect_drawing.h).
#include "bdpt/inspect_drawing.h"

#include <algorithm>
#include <cmath>

#include "bdpt/bitmap_font.h"
#include "camera/camera.h"

namespace edubpt {

Vec3 eye_colour() { return {0.25, 0.65, 1.0}; }
Vec3 light_colour() { return {1.0, 0.6, 0.1}; }
Vec3 status_colour(ConnectionStatus s) {
    switch (s) {
    case ConnectionStatus::Contributes: return {0.2, 1.0, 0.3};
    case ConnectionStatus::Blocked: return {1.0, 0.15, 0.1};
    case ConnectionStatus::Specular: return {0.75, 0.3, 1.0};
    case ConnectionStatus::NotOnSensor:
    case ConnectionStatus::Zero: break;
    }
    return {0.5, 0.5, 0.5};
}

namespace {

using Side = InspectedConnection::Side;
using Ref = InspectedConnection::Ref;
const Vec3 kHighlight{1, 1, 1};

// Liang-Barsky: the part of segment a b inside [x0, x1] x [y0, y1]; false if none.
bool clip(Vec2& a, Vec2& b, double x0, double y0, double x1, double y1) {
    double t0 = 0, t1 = 1;
    const Vec2 d = b - a;
    const double p[4] = {-d.x, d.x, -d.y, d.y};
    const double q[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
    for (int i = 0; i < 4; ++i) {
        if (p[i] == 0) {
            if (q[i] < 0) return false;
            continue;
        }
        const double r = q[i] / p[i];
        if (p[i] < 0) t0 = std::max(t0, r);
        else t1 = std::min(t1, r);
        if (t0 > t1) return false;
    }
    const Vec2 a0 = a;
    a = a0 + d * t0;
    b = a0 + d * t1;
    return true;
}

void add_line(Drawing& d, Vec2 a, Vec2 b, const Vec3& colour, double width, bool dashed, int connection) {
    if (!(std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(b.x) && std::isfinite(b.y))) return;
    if (!clip(a, b, 0, 0, d.width, d.height)) return;
    d.lines.push_back({a, b, colour, width, dashed, connection});
}

DrawMark::Shape shape_of(VertexKind k) {
    switch (k) {
    case VertexKind::Lens: return DrawMark::Shape::Ring;
    case VertexKind::Light: return DrawMark::Shape::Diamond;
    case VertexKind::Specular: return DrawMark::Shape::Square;
    case VertexKind::Surface: break;
    }
    return DrawMark::Shape::Dot;
}

std::string label_of(const Ref& r) {
    std::string label(1, r.side == Side::Light ? 'y' : r.side == Side::Eye ? 'x' : 'c');
    label += std::to_string(r.index);  // appended: GCC 12 warns (-Wrestrict) on "x" + ...
    return label;
}

bool on_path(const InspectedConnection* c, const Ref& r) {
    if (!c) return false;
    for (const Ref& q : c->vertices)
        if (q.side == r.side && q.index == r.index) return true;
    return false;
}

// The vertices of both subpaths and the lens crossings, in drawing order.
std::vector<Ref> all_vertices(const SampleInspection& in) {
    std::vector<Ref> refs;
    for (int i = 0; i < int(in.eye.size()); ++i) refs.push_back({Side::Eye, i});
    for (int i = 0; i < int(in.light.size()); ++i) refs.push_back({Side::Light, i});
    for (int i = 0; i < int(in.crossings.size()); ++i) refs.push_back({Side::Crossing, i});
    return refs;
}

// Both drawings: the subpaths as polylines, every connection's segment, the
// selected connection's path on top, then the marks. `where` places a vertex
// (false: it has no place in this drawing); `border` where its mark goes.
template <class Where>
void draw_sample(Drawing& d, const SampleInspection& in, int selected, double width, Where where) {
    const InspectedConnection* sel =
        selected >= 0 && selected < int(in.connections.size()) ? &in.connections[selected] : nullptr;
    auto segment = [&](const Ref& a, const Ref& b, const Vec3& colour, double w, bool dashed, int connection) {
        Vec2 pa, pb;
        bool off;
        if (where(a, pa, off) && where(b, pb, off)) add_line(d, pa, pb, colour, w, dashed, connection);
    };
    for (int i = 0; i + 1 < int(in.eye.size()); ++i)
        segment({Side::Eye, i}, {Side::Eye, i + 1}, eye_colour(), width, false, -1);
    for (int i = 0; i + 1 < int(in.light.size()); ++i)
        segment({Side::Light, i}, {Side::Light, i + 1}, light_colour(), width, false, -1);
    for (int i = 0; i < int(in.connections.size()); ++i) {
        const InspectedConnection& c = in.connections[i];
        if (!c.from) continue;
        const bool blocked = c.status == ConnectionStatus::Blocked;
        segment(*c.from, *c.to, status_colour(c.status), i == selected ? 2.5 * width : 0.8 * width, blocked, i);
    }
    if (sel)
        for (std::size_t j = 0; j + 1 < sel->vertices.size(); ++j) {
            const bool connecting = sel->from && sel->vertices[j].side == sel->from->side &&
                                    sel->vertices[j].index == sel->from->index;
            if (!connecting) segment(sel->vertices[j], sel->vertices[j + 1], kHighlight, 2 * width, false, -1);
        }
    for (const Ref& r : all_vertices(in)) {
        Vec2 at;
        bool off = false;
        if (!where(r, at, off)) continue;
        const Vec3 colour = r.side == Side::Eye ? eye_colour() : r.side == Side::Light ? light_colour() : Vec3(0.8);
        d.marks.push_back({at, shape_of(in.kind(r)), colour, label_of(r), off, on_path(sel, r), r});
    }
}

}  // namespace

Drawing image_view(const SampleInspection& in, int selected) {
    Drawing d;
    d.width = in.width;
    d.height = in.height;
    const double margin = 6;
    const Vec2 centre(0.5 * in.width, 0.5 * in.height);
    // A vertex's place: its image point; the segments are clipped to the image
    // (a straight segment in front of the lens images as a straight segment), the
    // marks of vertices out of view go to the border, towards where they are.
    auto where = [&](const Ref& r, Vec2& at, bool& off) {
        if (in.kind(r) == VertexKind::Lens) return false;
        const ImagePoint image = in.image(r);
        at = Vec2(image.fx, image.fy);
        off = !image.in_image;
        return true;
    };
    draw_sample(d, in, selected, 1.5, where);
    for (DrawMark& m : d.marks) {
        if (!m.off_image) continue;
        const Vec2 dir = m.at - centre;
        double t = 1;
        if (std::abs(dir.x) > 0) t = std::min(t, (0.5 * in.width - margin) / std::abs(dir.x));
        if (std::abs(dir.y) > 0) t = std::min(t, (0.5 * in.height - margin) / std::abs(dir.y));
        m.at = centre + dir * t;
    }
    // Connections through the lens (t <= 1): a ring on the pixel each lands on.
    for (int i = 0; i < int(in.connections.size()); ++i) {
        const InspectedConnection& c = in.connections[i];
        const auto [s, t] = c.strategy;
        if (t > 1 || s == 0) continue;
        Vec2 at;
        if (c.px >= 0) {
            at = Vec2(c.px + 0.5, c.py + 0.5);
        } else {
            const ImagePoint y = in.image(*c.from);
            if (!y.in_image || t == 0) continue;  // lands nowhere on the sensor
            at = Vec2(y.fx, y.fy);
        }
        d.circles.push_back({at, i == selected ? 9.0 : 6.0, status_colour(c.status), i == selected ? 2.5 : 1.2,
                             c.status == ConnectionStatus::Blocked, i});
    }
    return d;
}

Drawing side_view(const SampleInspection& in, SideView view, int width, int height, int selected) {
    Drawing d;
    d.width = width;
    d.height = height;
    const Camera camera(in.camera);
    const Vec3 axis = camera.axis(), lens = camera.lens_center();
    const Vec3 right = glm::normalize(glm::cross(axis, in.camera.up)), up = glm::cross(right, axis);
    // Drawing axes: across and up the page; the cut plane's normal.
    const Vec3 across = view == SideView::Side ? axis : right;
    const Vec3 upward = view == SideView::Side ? up : axis;
    const Vec3 normal = view == SideView::Side ? right : up;
    auto plane = [&](const Vec3& p) { return Vec2(glm::dot(p - lens, across), glm::dot(p - lens, upward)); };

    // What must be in view: the camera, every vertex, the spheres smaller than that.
    const Vec3 sensor = lens - axis * camera.sensor_to_lens();
    const double sensor_half = 0.5 * (view == SideView::Side ? in.camera.sensor_height
                                                              : in.camera.sensor_height * in.width / in.height);
    Vec2 lo(plane(lens)), hi(lo);
    auto include = [&](const Vec2& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    };
    include(plane(sensor) - Vec2(0, sensor_half));
    include(plane(sensor) + Vec2(0, sensor_half));
    for (const Ref& r : all_vertices(in)) include(plane(in.point(r).p));
    const double content = glm::length(hi - lo);
    std::vector<bool> small(in.spheres.size());
    for (std::size_t i = 0; i < in.spheres.size(); ++i) {
        const Sphere& s = in.spheres[i];
        small[i] = s.radius < 5 * content;
        if (small[i]) {
            include(plane(s.center) - Vec2(s.radius));
            include(plane(s.center) + Vec2(s.radius));
        }
    }
    const Vec2 pad = (hi - lo) * 0.06 + Vec2(1.0);
    lo -= pad;
    hi += pad;
    const double scale = std::min(width / (hi.x - lo.x), height / (hi.y - lo.y));
    const Vec2 mid = 0.5 * (lo + hi);
    auto to_page = [&](const Vec2& q) {
        return Vec2(0.5 * width + (q.x - mid.x) * scale, 0.5 * height - (q.y - mid.y) * scale);
    };
    auto page = [&](const Vec3& p) { return to_page(plane(p)); };

    for (std::size_t i = 0; i < in.spheres.size(); ++i) {
        const Sphere& s = in.spheres[i];
        const Vec3 colour = s.is_emitter() ? Vec3(1.0, 0.95, 0.6) : glm::clamp(s.reflectance, 0.15, 1.0);
        if (small[i]) {  // its outline, seen square on
            d.circles.push_back({page(s.center), s.radius * scale, colour, 1.5, false, -1});
            continue;
        }
        // A wall: the circle it cuts from the plane, seen near the view as a line.
        const double off = glm::dot(s.center - lens, normal);
        if (std::abs(off) >= s.radius) continue;
        const double r = std::sqrt(s.radius * s.radius - off * off);
        const Vec2 c = plane(s.center), towards = mid - c;
        if (!(glm::length(towards) > 0)) continue;
        const Vec2 n = towards / glm::length(towards), tangent(-n.y, n.x);
        const Vec2 touch = c + n * r;
        const double reach = 4 * glm::length(hi - lo);
        add_line(d, to_page(touch - tangent * reach), to_page(touch + tangent * reach), colour, 2, false, -1);
    }
    // The camera: the lens (a short mark for a pinhole) and the sensor.
    const Vec3 lens_dir = view == SideView::Side ? up : right;
    const double lens_half = std::max(camera.lens_radius(), 0.5 / scale);
    add_line(d, page(lens - lens_dir * lens_half), page(lens + lens_dir * lens_half), Vec3(0.9), 3, false, -1);
    add_line(d, page(sensor - lens_dir * sensor_half), page(sensor + lens_dir * sensor_half), Vec3(0.6), 2, false,
             -1);
    auto where = [&](const Ref& r, Vec2& at, bool& off) {
        at = page(in.point(r).p);
        off = false;
        return true;
    };
    draw_sample(d, in, selected, 1.5, where);
    return d;
}

// ---------------------------------------------------------------------------
// Rasterizing

namespace {

void put(Image& im, int x, int y, const Vec3& c) {
    if (x >= 0 && y >= 0 && x < im.width && y < im.height) im.at(x, y) = c;
}

void disc(Image& im, const Vec2& c, double r, const Vec3& colour) {
    for (int y = int(std::floor(c.y - r)); y <= int(std::ceil(c.y + r)); ++y)
        for (int x = int(std::floor(c.x - r)); x <= int(std::ceil(c.x + r)); ++x)
            if (glm::length(Vec2(x + 0.5, y + 0.5) - c) <= r) put(im, x, y, colour);
}

constexpr double kDash = 9, kDashOn = 5;  // dash period and its drawn part, pixels

void paint_line(Image& im, const DrawLine& l) {
    const double len = glm::length(l.b - l.a);
    const int steps = std::max(1, int(std::ceil(len * 2)));
    for (int i = 0; i <= steps; ++i) {
        const double u = double(i) / steps;
        if (l.dashed && std::fmod(u * len, kDash) >= kDashOn) continue;
        disc(im, l.a + (l.b - l.a) * u, std::max(0.5, 0.5 * l.width), l.colour);
    }
}

void paint_circle(Image& im, const DrawCircle& c) {
    const double reach = c.radius + c.width;
    const int x0 = std::max(0, int(std::floor(c.centre.x - reach))), x1 = std::min(im.width - 1, int(c.centre.x + reach));
    const int y0 = std::max(0, int(std::floor(c.centre.y - reach))), y1 = std::min(im.height - 1, int(c.centre.y + reach));
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            const Vec2 q = Vec2(x + 0.5, y + 0.5) - c.centre;
            if (std::abs(glm::length(q) - c.radius) > 0.5 * std::max(1.0, c.width)) continue;
            if (c.dashed && std::fmod((std::atan2(q.y, q.x) + M_PI) * c.radius, kDash) >= kDashOn) continue;
            im.at(x, y) = c.colour;
        }
}

void paint_mark(Image& im, const DrawMark& m, int text_scale) {
    const double r = m.highlighted ? 5.5 : 4;
    const Vec3 black(0);
    const Vec3 fill = m.highlighted ? kHighlight : m.colour;
    switch (m.shape) {
    case DrawMark::Shape::Dot:
        disc(im, m.at, r + 1, black);
        disc(im, m.at, r, fill);
        break;
    case DrawMark::Shape::Square:
    case DrawMark::Shape::Diamond:
        for (int dy = -int(r) - 1; dy <= int(r) + 1; ++dy)
            for (int dx = -int(r) - 1; dx <= int(r) + 1; ++dx) {
                const double e = m.shape == DrawMark::Shape::Square ? std::max(std::abs(dx), std::abs(dy))
                                                                    : 0.7 * (std::abs(dx) + std::abs(dy));
                if (e <= r + 1) put(im, int(m.at.x) + dx, int(m.at.y) + dy, e <= r ? fill : black);
            }
        break;
    case DrawMark::Shape::Ring:
        paint_circle(im, {m.at, r + 1, black, 3.5, false, -1});
        paint_circle(im, {m.at, r + 1, fill, 1.5, false, -1});
        break;
    }
    if (m.off_image)  // a cross: this vertex is out of view
        for (int i = -7; i <= 7; ++i)
            for (int w = 0; w <= 1; ++w) {
                put(im, int(m.at.x) + i + w, int(m.at.y) + i, Vec3(1, 0.2, 0.2));
                put(im, int(m.at.x) + i + w, int(m.at.y) - i, Vec3(1, 0.2, 0.2));
            }
    const int tx = int(m.at.x) + 7, ty = int(m.at.y) - 7 * text_scale - 4;
    draw_text(im, tx + 1, ty + 1, m.label, text_scale, black);
    draw_text(im, tx, ty, m.label, text_scale, fill);
}

}  // namespace

void rasterize(const Drawing& d, Image& canvas) {
    if (canvas.width != d.width || canvas.height != d.height) canvas = Image(d.width, d.height);
    const int text_scale = d.width >= 800 ? 2 : 1;
    for (const DrawCircle& c : d.circles)
        if (c.connection < 0) paint_circle(canvas, c);
    for (const DrawLine& l : d.lines) paint_line(canvas, l);
    for (const DrawCircle& c : d.circles)
        if (c.connection >= 0) paint_circle(canvas, c);
    for (const DrawMark& m : d.marks) paint_mark(canvas, m, text_scale);
}

}  // namespace edubpt
