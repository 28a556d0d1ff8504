// build/edubpt-viewer-headless: the same interface drawn off-screen with OSMesa
// (no display, no GLFW), for tests, servers and the chapter's screenshots.
#include <GL/osmesa.h>
#include <imgui.h>
#include <imgui_impl_opengl2.h>

#include <chrono>
#include <stdexcept>
#include <vector>

#include "viewer/app.h"

namespace {

class OsMesaPlatform : public edubpt::viewer::Platform {
public:
    void open(int width, int height, const char*) override {
        w_ = width;
        h_ = height;
        ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
        if (!ctx_) throw std::runtime_error("cannot create an OSMesa context");
        buffer_.assign(size_t(w_) * h_ * 4, 0);
        if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, w_, h_))
            throw std::runtime_error("cannot make the OSMesa context current");
        ImGui_ImplOpenGL2_Init();
        last_ = std::chrono::steady_clock::now();
    }
    bool begin_frame() override {
        ImGuiIO& io = ImGui::GetIO();
        io.DisplaySize = ImVec2(float(w_), float(h_));
        io.DisplayFramebufferScale = ImVec2(1, 1);
        const auto now = std::chrono::steady_clock::now();
        io.DeltaTime = std::max(1e-4f, std::chrono::duration<float>(now - last_).count());
        last_ = now;
        ImGui_ImplOpenGL2_NewFrame();
        return true;
    }
    void draw() override {
        glViewport(0, 0, w_, h_);
        glClearColor(0.08f, 0.08f, 0.09f, 1);
        glClear(GL_COLOR_BUFFER_BIT);
        ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
        glFinish();
    }
    void present() override {}
    int framebuffer_width() const override { return w_; }
    int framebuffer_height() const override { return h_; }
    bool headless() const override { return true; }
    void close() override {
        if (!ctx_) return;
        ImGui_ImplOpenGL2_Shutdown();
        OSMesaDestroyContext(ctx_);
        ctx_ = nullptr;
    }

private:
    OSMesaContext ctx_ = nullptr;
    std::vector<unsigned char> buffer_;
    int w_ = 0, h_ = 0;
    std::chrono::steady_clock::time_point last_;
};

}  // namespace

int main(int argc, char** argv) {
    OsMesaPlatform platform;
    return edubpt::viewer::run_viewer(argc, argv, platform);
}
