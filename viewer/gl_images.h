// Images in and out of OpenGL: the textures the panels draw the snapshot's images
// with, and the framebuffer read back (screenshots, the --expect-rendered check).
// OpenGL 1.x calls only; each program links its own GL (viewer/CMakeLists.txt).
#pragma once
#include <cstdint>
#include <string>

#include "viewer/display.h"
#include "viewer/layout.h"

namespace edubpt::viewer {

// One RGBA texture, clamped at its edges; nearest-neighbour filtering unless told.
class Texture {
public:
    Texture();
    ~Texture();
    Texture(const Texture&) = delete;
    Texture& operator=(const Texture&) = delete;
    void filter(bool nearest);
    // Replace the texture's pixels with `rgba` of `width` x `height`.
    void upload(const Rgba& rgba, int width, int height);
    // The handle ImGui's draw calls take (ImTextureID).
    void* handle() const { return reinterpret_cast<void*>(static_cast<std::intptr_t>(id_)); }

private:
    unsigned id_ = 0;
    int width_ = 0, height_ = 0;
};

// Read the framebuffer (bottom-up) and write it as a PNG, top row first.
void save_framebuffer_png(const std::string& path, int width, int height);
// Standard deviation of the grey levels of a screen region of the framebuffer
// (of height `fb_height`): about 0 for a blank region.
double framebuffer_spread(const Rect& region, int fb_height);

}  // namespace edubpt::viewer
