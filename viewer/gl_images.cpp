#include "viewer/gl_images.h"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <stb_image_write.h>

namespace edubpt::viewer {

Texture::Texture() {
    GLuint id = 0;
    glGenTextures(1, &id);
    id_ = id;
    glBindTexture(GL_TEXTURE_2D, id_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP);
    filter(true);
}

Texture::~Texture() {
    const GLuint id = id_;
    glDeleteTextures(1, &id);
}

void Texture::filter(bool nearest) {
    glBindTexture(GL_TEXTURE_2D, id_);
    const GLint f = nearest ? GL_NEAREST : GL_LINEAR;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, f);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, f);
}

void Texture::upload(const Rgba& rgba, int w, int h) {
    glBindTexture(GL_TEXTURE_2D, id_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    if (w == width_ && h == height_)
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    else
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    width_ = w;
    height_ = h;
}

void save_framebuffer_png(const std::string& path, int w, int h) {
    std::vector<unsigned char> rgba(size_t(w) * h * 4), flipped(rgba.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    for (int y = 0; y < h; ++y)  // OpenGL reads bottom-up
        std::copy_n(&rgba[size_t(h - 1 - y) * w * 4], size_t(w) * 4, &flipped[size_t(y) * w * 4]);
    for (size_t i = 3; i < flipped.size(); i += 4) flipped[i] = 255;
    const std::string tmp = path + ".tmp.png";
    if (!stbi_write_png(tmp.c_str(), w, h, 4, flipped.data(), w * 4))
        throw std::runtime_error(path + ": cannot write screenshot");
    std::filesystem::rename(tmp, path);
}

double framebuffer_spread(const Rect& r, int fb_height) {
    const int w = int(r.w), h = int(r.h);
    if (w <= 0 || h <= 0) return 0;
    std::vector<unsigned char> rgba(size_t(w) * h * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(int(r.x), fb_height - int(r.y) - h, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    double sum = 0, sq = 0;
    for (size_t i = 0; i < rgba.size(); i += 4) {
        const double g = (rgba[i] + rgba[i + 1] + rgba[i + 2]) / 3.0;
        sum += g;
        sq += g * g;
    }
    const double n = double(w) * h, m = sum / n;
    return std::sqrt(std::max(0.0, sq / n - m * m));
}

}  // namespace edubpt::viewer
