// The viewer's program, shared by the window (GLFW) and the headless (OSMesa)
// executables; each provides a Platform and links its own OpenGL.
#pragma once

struct ImGuiIO;

namespace edubpt::viewer {

class Platform {
public:
    virtual ~Platform() = default;
    // Create the window or off-screen buffer and the ImGui backends.
    virtual void open(int width, int height, const char* title) = 0;
    // Poll input, start the backends' frame; false when the window was closed.
    virtual bool begin_frame() = 0;
    // After ImGui::Render: draw, (screenshot happens here), then present.
    virtual void draw() = 0;
    virtual void present() = 0;
    virtual int framebuffer_width() const = 0;
    virtual int framebuffer_height() const = 0;
    virtual bool headless() const = 0;
    // Wait for the display's refresh at every frame (before open()).
    virtual void set_vsync(bool) {}
    virtual void close() = 0;
};

// The whole program: options, session, interface, main loop. Returns the exit status.
int run_viewer(int argc, char** argv, Platform& platform);

}  // namespace edubpt::viewer
