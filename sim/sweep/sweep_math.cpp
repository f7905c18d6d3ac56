#include "sweep/sweep_math.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace texsim::sweep {

std::vector<std::vector<std::size_t>> cartesian_product(const std::vector<std::size_t>& sizes) {
    std::vector<std::vector<std::size_t>> out;
    for (std::size_t n : sizes)
        if (n == 0) return out;
    std::vector<std::size_t> idx(sizes.size(), 0);
    for (;;) {
        out.push_back(idx);
        // Odometer: the last axis turns fastest.
        std::size_t k = sizes.size();
        while (k > 0) {
            --k;
            if (++idx[k] < sizes[k]) break;
            idx[k] = 0;
            if (k == 0) return out;
        }
        if (sizes.empty()) return out;
    }
}

void Psnr::add(const Rgba8& c, const std::array<double, 4>& golden) {
    for (int k = 0; k < 3; ++k) {
        const double d = double(c[std::size_t(k)]) - golden[std::size_t(k)];
        sum_sq_ += d * d;
    }
    samples_ += 3;
}

double Psnr::db() const {
    return psnr_db(mse());
}

double psnr_db(double mse) {
    if (!(mse > 0)) return std::numeric_limits<double>::infinity();
    return 20.0 * std::log10(255.0) - 10.0 * std::log10(mse);
}

std::vector<std::size_t> pareto_front_axes(const std::vector<std::vector<double>>& points) {
    const std::size_t axes = points.empty() ? 0 : points[0].size();
    for (const std::vector<double>& p : points)
        if (p.size() != axes)
            throw std::invalid_argument("pareto_front_axes: points with different numbers of axes");
    const auto has_nan = [](const std::vector<double>& p) {
        return std::any_of(p.begin(), p.end(), [](double v) { return std::isnan(v); });
    };
    const auto dominates = [axes](const std::vector<double>& a, const std::vector<double>& b) {
        bool better = false;
        for (std::size_t k = 0; k < axes; ++k) {
            if (a[k] > b[k]) return false;
            better = better || a[k] < b[k];
        }
        return better;
    };
    std::vector<std::size_t> front;
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (has_nan(points[i])) continue;
        bool dominated = false;
        for (std::size_t j = 0; j < points.size() && !dominated; ++j)
            dominated = j != i && !has_nan(points[j]) && dominates(points[j], points[i]);
        if (!dominated) front.push_back(i);
    }
    std::sort(front.begin(), front.end(), [&](std::size_t a, std::size_t b) {
        for (std::size_t k = 0; k < axes; ++k)
            if (points[a][k] != points[b][k]) return points[a][k] < points[b][k];
        return a < b;
    });
    return front;
}

std::vector<std::size_t> pareto_front(const std::vector<ParetoPoint>& points) {
    std::vector<std::vector<double>> axes;
    axes.reserve(points.size());
    for (const ParetoPoint& p : points) axes.push_back({p.cost, p.error});
    return pareto_front_axes(axes);
}

} // namespace texsim::sweep
