// build/edubpt-viewer: the viewer in a window (GLFW, OpenGL 2 through libGL).
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl2.h>

#include <cstdio>
#include <stdexcept>

#include "viewer/app.h"

namespace {

class GlfwPlatform : public edubpt::viewer::Platform {
public:
    void open(int width, int height, const char* title) override {
        glfwSetErrorCallback([](int code, const char* text) { std::fprintf(stderr, "GLFW error %d: %s\n", code, text); });
        if (!glfwInit()) throw std::runtime_error("cannot initialise GLFW (is there a display? try xvfb-run -a)");
        glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 2);
        glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
        window_ = glfwCreateWindow(width, height, title, nullptr, nullptr);
        if (!window_) {
            glfwTerminate();
            throw std::runtime_error("cannot open a window");
        }
        glfwMakeContextCurrent(window_);
        glfwSwapInterval(vsync_ ? 1 : 0);
        ImGui_ImplGlfw_InitForOpenGL(window_, true);
        ImGui_ImplOpenGL2_Init();
    }
    bool begin_frame() override {
        glfwPollEvents();
        if (glfwWindowShouldClose(window_)) return false;
        ImGui_ImplOpenGL2_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        return true;
    }
    void draw() override {
        glfwGetFramebufferSize(window_, &fb_w_, &fb_h_);
        glViewport(0, 0, fb_w_, fb_h_);
        glClearColor(0.08f, 0.08f, 0.09f, 1);
        glClear(GL_COLOR_BUFFER_BIT);
        ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
    }
    void present() override { glfwSwapBuffers(window_); }
    int framebuffer_width() const override { return fb_w_; }
    int framebuffer_height() const override { return fb_h_; }
    bool headless() const override { return false; }
    void set_vsync(bool on) override { vsync_ = on; }
    void close() override {
        if (!window_) return;
        ImGui_ImplOpenGL2_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        glfwDestroyWindow(window_);
        glfwTerminate();
        window_ = nullptr;
    }

private:
    GLFWwindow* window_ = nullptr;
    int fb_w_ = 0, fb_h_ = 0;
    bool vsync_ = true;
};

}  // namespace

int main(int argc, char** argv) {
    GlfwPlatform platform;
    return edubpt::viewer::run_viewer(argc, argv, platform);
}
