// The 5x7 bitmap font (src/bdpt/bitmap_font.h).
#include "bdpt/bitmap_font.h"

namespace edubpt {
namespace {

const unsigned char* glyph(char c) {
    static const unsigned char digits[10][7] = {
        {14, 17, 19, 21, 25, 17, 14}, {4, 12, 4, 4, 4, 4, 14},   {14, 17, 1, 2, 4, 8, 31},
        {31, 2, 4, 2, 1, 17, 14},     {2, 6, 10, 18, 31, 2, 2},  {31, 16, 30, 1, 1, 17, 14},
        {6, 8, 16, 30, 17, 17, 14},   {31, 1, 2, 4, 8, 8, 8},    {14, 17, 17, 14, 17, 17, 14},
        {14, 17, 17, 15, 1, 2, 12}};
    static const unsigned char s[7] = {0, 0, 14, 16, 14, 1, 30};
    static const unsigned char t[7] = {8, 8, 28, 8, 8, 9, 6};
    static const unsigned char k[7] = {16, 16, 18, 20, 24, 20, 18};
    static const unsigned char eq[7] = {0, 0, 31, 0, 31, 0, 0};
    static const unsigned char gt[7] = {8, 4, 2, 1, 2, 4, 8};
    static const unsigned char x[7] = {0, 0, 17, 10, 4, 10, 17};
    static const unsigned char y[7] = {0, 0, 17, 17, 15, 1, 14};
    static const unsigned char blank[7] = {0, 0, 0, 0, 0, 0, 0};
    if (c >= '0' && c <= '9') return digits[c - '0'];
    switch (c) {
    case 's': return s;
    case 't': return t;
    case 'k': return k;
    case '=': return eq;
    case '>': return gt;
    case 'x': return x;
    case 'y': return y;
    default: return blank;
    }
}

}  // namespace

void draw_text(Image& im, int x, int y, const std::string& text, int scale, const Vec3& colour) {
    for (char c : text) {
        const unsigned char* g = glyph(c);
        for (int row = 0; row < 7; ++row)
            for (int col = 0; col < 5; ++col)
                if (g[row] & (16 >> col))
                    for (int dy = 0; dy < scale; ++dy)
                        for (int dx = 0; dx < scale; ++dx) {
                            const int px = x + col * scale + dx, py = y + row * scale + dy;
                            if (px >= 0 && px < im.width && py >= 0 && py < im.height) im.at(px, py) = colour;
                        }
        x += 6 * scale;
    }
}

}  // namespace edubpt
