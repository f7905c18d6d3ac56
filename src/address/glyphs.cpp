// Contour glyph texture (SPEC §4.5 input): a stroke font defined as line segments and circles on
// a 4 × 6 unit grid (y down), rendered to a distance-like T channel. Setup code: double is fine
// here, and the only libm call is the correctly rounded sqrt, so the texels are reproducible.
#include "texsim/texture.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <map>
#include <vector>

#include "core/strict_json.hpp"
#include "texsim/error.hpp"

namespace texsim {
namespace {

struct Pt {
    double x, y;
};
struct Circle {
    Pt c;
    double r;
};
struct Glyph {
    std::vector<std::vector<Pt>> strokes; // polylines
    std::vector<Circle> circles;
};

const std::map<char, Glyph>& font() {
    using P = std::vector<Pt>;
    static const std::map<char, Glyph> f{
        {' ', {}},
        {'A', {{P{{0, 6}, {2, 0}, {4, 6}}, P{{0.67, 4}, {3.33, 4}}}, {}}},
        {'E', {{P{{4, 0}, {0, 0}, {0, 6}, {4, 6}}, P{{0, 3}, {3, 3}}}, {}}},
        {'I', {{P{{2, 0}, {2, 6}}, P{{1, 0}, {3, 0}}, P{{1, 6}, {3, 6}}}, {}}},
        {'M', {{P{{0, 6}, {0, 0}, {2, 3}, {4, 0}, {4, 6}}}, {}}},
        {'S',
         {{P{{4, 1},
             {3, 0},
             {1, 0},
             {0, 1},
             {0, 2},
             {1, 3},
             {3, 3},
             {4, 4},
             {4, 5},
             {3, 6},
             {1, 6},
             {0, 5}}},
          {}}},
        {'T', {{P{{0, 0}, {4, 0}}, P{{2, 0}, {2, 6}}}, {}}},
        {'X', {{P{{0, 0}, {4, 6}}, P{{4, 0}, {0, 6}}}, {}}},
        {'0', {{P{{0, 0}, {4, 0}, {4, 6}, {0, 6}, {0, 0}}, P{{0, 6}, {4, 0}}}, {}}},
        {'1', {{P{{1, 1}, {2, 0}, {2, 6}}, P{{1, 6}, {3, 6}}}, {}}},
        {'2', {{P{{0, 0}, {4, 0}, {4, 3}, {0, 3}, {0, 6}, {4, 6}}}, {}}},
        {'3', {{P{{0, 0}, {4, 0}, {4, 6}, {0, 6}}, P{{1, 3}, {4, 3}}}, {}}},
        {'4', {{P{{0, 0}, {0, 3}, {4, 3}}, P{{3, 0}, {3, 6}}}, {}}},
        {'5', {{P{{4, 0}, {0, 0}, {0, 3}, {4, 3}, {4, 6}, {0, 6}}}, {}}},
        {'6', {{P{{4, 0}, {0, 0}, {0, 6}, {4, 6}, {4, 3}, {0, 3}}}, {}}},
        {'7', {{P{{0, 0}, {4, 0}, {1, 6}}}, {}}},
        {'8', {{P{{0, 0}, {4, 0}, {4, 6}, {0, 6}, {0, 0}}, P{{0, 3}, {4, 3}}}, {}}},
        {'9', {{P{{4, 3}, {0, 3}, {0, 0}, {4, 0}, {4, 6}, {0, 6}}}, {}}},
        {'+', {{P{{2, 1}, {2, 5}}, P{{0, 3}, {4, 3}}}, {}}},
        {'-', {{P{{0, 3}, {4, 3}}}, {}}},
        {'o', {{}, {Circle{{2, 3}, 2}}}},
    };
    return f;
}

double segment_distance(Pt p, Pt a, Pt b) {
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    const double ex = p.x - (a.x + t * dx), ey = p.y - (a.y + t * dy);
    return std::sqrt(ex * ex + ey * ey);
}

} // namespace

const std::string& glyph_charset() {
    static const std::string s = [] {
        std::string r;
        for (const auto& [c, g] : font()) r += c;
        return r;
    }();
    return s;
}

MipLevel make_glyph_texture(const std::string& text, int width, int height) {
    if (text.empty()) throw InputError("", "contour glyph texture: empty text");
    std::vector<const Glyph*> glyphs;
    for (char c : text) {
        const auto it = font().find(c);
        if (it == font().end())
            throw InputError("", "contour glyph texture: no glyph for '" +
                                     printable(std::string_view(&c, 1)) + "' (have \"" +
                                     glyph_charset() + "\")");
        glyphs.push_back(&it->second);
    }
    const int n = int(glyphs.size());
    const double cell_w = double(width) / n;
    const double k = std::min(cell_w / 6, double(height) / 8); // texels per font unit
    const double half_stroke = 0.5 * k;
    const double y0 = (double(height) - 8 * k) / 2 + k; // top of the 4 × 6 glyph box
    auto glyph_x0 = [&](int c) { return c * cell_w + (cell_w - 6 * k) / 2 + k; };
    auto to_texels = [&](Pt g, int c) { return Pt{glyph_x0(c) + g.x * k, y0 + g.y * k}; };

    // Each glyph's segments and circles in texel coordinates.
    struct Shape {
        std::vector<std::array<Pt, 2>> segs;
        std::vector<Circle> circles;
    };
    std::vector<Shape> shapes(static_cast<std::size_t>(n));
    for (int c = 0; c < n; ++c) {
        for (const auto& poly : glyphs[std::size_t(c)]->strokes)
            for (std::size_t s = 1; s < poly.size(); ++s)
                shapes[std::size_t(c)].segs.push_back(
                    {to_texels(poly[s - 1], c), to_texels(poly[s], c)});
        for (const Circle& ci : glyphs[std::size_t(c)]->circles)
            shapes[std::size_t(c)].circles.push_back({to_texels(ci.c, c), ci.r * k});
    }

    MipLevel l;
    l.width = width;
    l.height = height;
    l.texels.resize(std::size_t(width) * height);
    for (int j = 0; j < height; ++j)
        for (int i = 0; i < width; ++i) {
            const Pt p{i + 0.5, j + 0.5};
            // Strokes stay within half a unit of their cell's glyph box; neighbours suffice.
            const int cell = std::clamp(int(p.x / cell_w), 0, n - 1);
            double d = 1e300;
            for (int c = std::max(0, cell - 1); c <= std::min(n - 1, cell + 1); ++c) {
                for (const auto& s : shapes[std::size_t(c)].segs)
                    d = std::min(d, segment_distance(p, s[0], s[1]));
                for (const Circle& ci : shapes[std::size_t(c)].circles) {
                    const double dx = p.x - ci.c.x, dy = p.y - ci.c.y;
                    d = std::min(d, std::fabs(std::sqrt(dx * dx + dy * dy) - ci.r));
                }
            }
            const double sd = half_stroke - d; // inside positive
            const double t = std::clamp(0.5 + sd / 1.5, 0.0, 1.0);
            const auto q = std::uint8_t(std::min(255.0, std::floor(t * 256 + 0.5)));
            l.at(i, j) = {255, 255, 255, q};
        }
    return l;
}

} // namespace texsim
