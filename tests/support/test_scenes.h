// Scenes the tests build from the project's scene files.
#pragma once
#include "core/scene_file.h"

namespace edubpt::testing {

// A scene file at a smaller resolution (same sensor, fewer pixels): fast tests.
inline Scene small_scene(const char* file, int width, int height) {
    Scene s = load_scene(file);
    s.camera.width = width;
    s.camera.height = height;
    s.prepare();
    return s;
}

// The Cornell box with its mirror and glass balls made diffuse: every path then
// has a diffuse vertex before the lens, so t = 1 can make it too.
inline Scene diffuse_cornell(int width, int height) {
    Scene s = small_scene("scenes/cornell.toml", width, height);
    for (Sphere& sp : s.spheres)
        if (sp.is_specular()) {
            sp.material = Material::Diffuse;
            sp.reflectance = Vec3(0.6);
        }
    s.prepare();
    return s;
}

}  // namespace edubpt::testing
