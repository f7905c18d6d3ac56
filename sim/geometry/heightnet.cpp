// A height net's piecewise-linear surface intersected in double: the triangles of a block of
// cells (refining Embree's float grid hit) or of every cell under the ray's path (the
// reference without Embree).
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "geometry/shapes.hpp"

namespace texsim::geometry_detail {

namespace {

double sample_x(const HeightField& f, int i) {
    return -1.0 + 2.0 * i / (f.width - 1);
}
double sample_y(const HeightField& f, int j) {
    return -1.0 + 2.0 * j / (f.height - 1);
}
double height(const HeightField& f, int i, int j) {
    return f.z[static_cast<std::size_t>(j) * static_cast<std::size_t>(f.width) +
               static_cast<std::size_t>(i)];
}

struct TriangleHit {
    double t, b1, b2;
};

// Möller–Trumbore in double, edges included (a hit on a shared edge is found in both
// triangles with the same t).
std::optional<TriangleHit> intersect_triangle(const Ray& r, const glm::dvec3& p0,
                                              const glm::dvec3& p1, const glm::dvec3& p2) {
    const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
    const glm::dvec3 pv = glm::cross(r.dir, e2);
    const double det = glm::dot(e1, pv);
    if (det == 0) return std::nullopt;
    const double inv = 1.0 / det;
    const glm::dvec3 tv = r.origin - p0;
    const double b1 = glm::dot(tv, pv) * inv;
    if (!(b1 >= 0 && b1 <= 1)) return std::nullopt;
    const glm::dvec3 qv = glm::cross(tv, e1);
    const double b2 = glm::dot(r.dir, qv) * inv;
    if (!(b2 >= 0 && b1 + b2 <= 1)) return std::nullopt;
    const double t = glm::dot(e2, qv) * inv;
    if (!(t > r.t_min && t < r.t_max)) return std::nullopt;
    return TriangleHit{t, b1, b2};
}

// The +z unit normal of the triangle p0, p1, p2 (counter-clockwise seen from above).
glm::dvec3 up_normal(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2) {
    return normalized_or(glm::cross(p1 - p0, p2 - p0), glm::dvec3(0, 0, 1));
}

// The ray's parameter interval inside lo ≤ p ≤ hi (an empty interval when it misses).
void clip_to_box(const Ray& r, const glm::dvec3& lo, const glm::dvec3& hi, double& t0, double& t1) {
    t0 = r.t_min, t1 = r.t_max;
    for (int k = 0; k < 3; ++k) {
        const double o = r.origin[k], d = r.dir[k];
        if (d == 0) {
            if (o < lo[k] || o > hi[k]) t0 = 1, t1 = 0;
            continue;
        }
        double a = (lo[k] - o) / d, b = (hi[k] - o) / d;
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a), t1 = std::min(t1, b);
    }
}

int clamp_cell(double g, int cells) {
    if (!(g > 0)) return 0; // also NaN
    if (g >= cells - 1) return cells - 1;
    return static_cast<int>(g);
}

} // namespace

glm::dvec3 net_sample(const HeightField& f, int i, int j) {
    return {sample_x(f, i), sample_y(f, j), height(f, i, j)};
}

std::optional<NetHit> intersect_net_cells(const HeightField& f, const Ray& r, int i0, int i1,
                                          int j0, int j1) {
    i0 = std::max(i0, 0), j0 = std::max(j0, 0);
    i1 = std::min(i1, f.width - 2), j1 = std::min(j1, f.height - 2);
    std::optional<NetHit> best;
    Ray window = r;
    for (int j = j0; j <= j1; ++j) {
        for (int i = i0; i <= i1; ++i) {
            const glm::dvec3 v00 = net_sample(f, i, j), v10 = net_sample(f, i + 1, j);
            const glm::dvec3 v01 = net_sample(f, i, j + 1), v11 = net_sample(f, i + 1, j + 1);
            if (const auto a = intersect_triangle(window, v00, v10, v01)) {
                best = NetHit{a->t, i, j, false, a->b1, a->b2, up_normal(v00, v10, v01)};
                window.t_max = a->t;
            }
            if (const auto b = intersect_triangle(window, v11, v01, v10)) {
                best = NetHit{b->t, i, j, true, b->b1, b->b2, up_normal(v11, v01, v10)};
                window.t_max = b->t;
            }
        }
    }
    return best;
}

std::optional<NetHit> intersect_net(const HeightField& f, const Ray& r) {
    double t0, t1;
    clip_to_box(r, glm::dvec3(-1, -1, net_min_z(f)), glm::dvec3(1, 1, net_max_z(f)), t0, t1);
    if (!(t0 <= t1)) return std::nullopt;
    const int cx = f.width - 1, cy = f.height - 1;
    // Grid coordinates: cell i spans gx ∈ [i, i+1].
    const bool along_x = std::abs(r.dir.x) * cx >= std::abs(r.dir.y) * cy;
    const auto grid = [&](double t, bool x) {
        return x ? (r.origin.x + t * r.dir.x + 1.0) * 0.5 * cx
                 : (r.origin.y + t * r.dir.y + 1.0) * 0.5 * cy;
    };
    const auto g_major = [&](double t) { return grid(t, along_x); };
    const auto g_minor = [&](double t) { return grid(t, !along_x); };
    const double d_major = along_x ? r.dir.x * 0.5 * cx : r.dir.y * 0.5 * cy;
    const int cells_major = along_x ? cx : cy;
    // Each column (or row) the path crosses, with the minor cells its piece of path touches;
    // one cell of margin on every side so that rounding at cell borders loses nothing.
    const double m0 = g_major(t0), m1 = g_major(t1);
    const int c_lo = clamp_cell(std::min(m0, m1), cells_major) - 1;
    const int c_hi = clamp_cell(std::max(m0, m1), cells_major) + 1;
    std::optional<NetHit> best;
    Ray window = r;
    for (int c = std::max(c_lo, 0); c <= std::min(c_hi, cells_major - 1); ++c) {
        double s0 = t0, s1 = t1;
        if (d_major != 0) {
            const double origin_major = g_major(0);
            double a = (c - origin_major) / d_major, b = (c + 1 - origin_major) / d_major;
            if (a > b) std::swap(a, b);
            s0 = std::max(s0, a), s1 = std::min(s1, b);
            if (s0 > s1) s0 = s1 = std::clamp(0.5 * (a + b), t0, t1);
        }
        const double n0 = g_minor(s0), n1 = g_minor(s1);
        const int lo = clamp_cell(std::min(n0, n1), along_x ? cy : cx) - 1;
        const int hi = clamp_cell(std::max(n0, n1), along_x ? cy : cx) + 1;
        const auto h = along_x ? intersect_net_cells(f, window, c, c, lo, hi)
                               : intersect_net_cells(f, window, lo, hi, c, c);
        if (h) best = h, window.t_max = h->t;
    }
    return best;
}

std::vector<glm::dvec3> net_sample_normals(const HeightField& f) {
    std::vector<glm::dvec3> n(static_cast<std::size_t>(f.width) *
                              static_cast<std::size_t>(f.height));
    for (int j = 0; j < f.height; ++j) {
        for (int i = 0; i < f.width; ++i) {
            const int il = std::max(i - 1, 0), ir = std::min(i + 1, f.width - 1);
            const int jl = std::max(j - 1, 0), jr = std::min(j + 1, f.height - 1);
            const double dzdx =
                (height(f, ir, j) - height(f, il, j)) / (sample_x(f, ir) - sample_x(f, il));
            const double dzdy =
                (height(f, i, jr) - height(f, i, jl)) / (sample_y(f, jr) - sample_y(f, jl));
            n[static_cast<std::size_t>(j) * static_cast<std::size_t>(f.width) +
              static_cast<std::size_t>(i)] = glm::normalize(glm::dvec3(-dzdx, -dzdy, 1.0));
        }
    }
    return n;
}

glm::dvec3 net_shading_normal(const HeightField& f, const std::vector<glm::dvec3>& normals,
                              const NetHit& h) {
    const auto at = [&](int i, int j) {
        return normals[static_cast<std::size_t>(j) * static_cast<std::size_t>(f.width) +
                       static_cast<std::size_t>(i)];
    };
    const double b0 = 1.0 - h.b1 - h.b2;
    // Triangle A: v00, v10, v01; triangle B: v11, v01, v10.
    const glm::dvec3 n =
        h.upper ? b0 * at(h.i + 1, h.j + 1) + h.b1 * at(h.i, h.j + 1) + h.b2 * at(h.i + 1, h.j)
                : b0 * at(h.i, h.j) + h.b1 * at(h.i + 1, h.j) + h.b2 * at(h.i, h.j + 1);
    return normalized_or(n, h.normal);
}

double net_min_z(const HeightField& f) {
    return *std::min_element(f.z.begin(), f.z.end());
}
double net_max_z(const HeightField& f) {
    return *std::max_element(f.z.begin(), f.z.end());
}

} // namespace texsim::geometry_detail
