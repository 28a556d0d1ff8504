// The two drawings of an inspected sample (src/bdpt/inspect.h), as lists of
// lines, circles and marks in the drawing's pixel coordinates: the same lists
// become a PNG here (rasterize) and ImGui draw calls in the viewer
// (viewer/inspect_panel.cpp), and the tests read them.
//
//   image view: over the rendered image, every vertex seen through the sample's
//     lens point x0; a vertex outside the image (or behind the lens) is drawn at
//     the border with a cross. The lens vertices themselves have no place in it:
//     a connection with t <= 1 is drawn as a ring on the pixel it lands on.
//   side view (or top view): the scene cut by the plane through the lens centre
//     that holds the camera's axis and its up (or right) direction, seen square
//     on: small spheres as their outlines, the walls (spheres far larger than
//     the scene) as the lines they cut from that plane; the camera's lens and
//     sensor; the paths projected orthographically.
#pragma once
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "bdpt/inspect.h"
#include "core/image.h"

namespace edubpt {

using Vec2 = glm::dvec2;

struct DrawLine {
    Vec2 a, b;
    Vec3 colour;
    double width = 1;
    bool dashed = false;
    int connection = -1;  // index into SampleInspection::connections, or -1 (a subpath's segment)
};
struct DrawCircle {
    Vec2 centre;
    double radius = 1;
    Vec3 colour;
    double width = 1;
    bool dashed = false;
    int connection = -1;
};
struct DrawMark {
    enum class Shape { Dot, Square, Diamond, Ring };  // surface, specular, light, lens
    Vec2 at;
    Shape shape = Shape::Dot;
    Vec3 colour;
    std::string label;     // "x1", "y0", "c0" (a lens crossing)
    bool off_image = false;  // drawn at the border: the vertex is not in view
    bool highlighted = false;
    InspectedConnection::Ref vertex{InspectedConnection::Side::Eye, 0};
};
struct Drawing {
    int width = 0, height = 0;
    std::vector<DrawCircle> circles;  // drawn first
    std::vector<DrawLine> lines;
    std::vector<DrawMark> marks;      // drawn last
};

enum class SideView { Side, Top };

// `selected`: index of the highlighted connection, or -1.
Drawing image_view(const SampleInspection& in, int selected);
Drawing side_view(const SampleInspection& in, SideView view, int width, int height, int selected);

// Paint a drawing into `canvas` (of the drawing's size; e.g. the rendered image).
void rasterize(const Drawing& d, Image& canvas);

// Colours (linear RGB) of the subpaths and of a connection's status.
Vec3 eye_colour();
Vec3 light_colour();
Vec3 status_colour(ConnectionStatus s);

}  // namespace edubpt
