#include "sweep/sweep_math.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

std::vector<std::size_t> pareto_front(const std::vector<ParetoPoint>& points) {
    const auto dominates = [](const ParetoPoint& a, const ParetoPoint& b) {
        return a.error <= b.error && a.cost <= b.cost && (a.error < b.error || a.cost < b.cost);
    };
    std::vector<std::size_t> front;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const ParetoPoint& p = points[i];
        if (std::isnan(p.error) || std::isnan(p.cost)) continue;
        bool dominated = false;
        for (std::size_t j = 0; j < points.size() && !dominated; ++j)
            dominated = j != i && !std::isnan(points[j].error) && !std::isnan(points[j].cost) &&
                        dominates(points[j], p);
        if (!dominated) front.push_back(i);
    }
    std::sort(front.begin(), front.end(), [&](std::size_t a, std::size_t b) {
        if (points[a].cost != points[b].cost) return points[a].cost < points[b].cost;
        if (points[a].error != points[b].error) return points[a].error < points[b].error;
        return a < b;
    });
    return front;
}

} // namespace texsim::sweep
