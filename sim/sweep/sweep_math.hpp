// The arithmetic of `texsim sweep` (docs/accuracy.md), apart from the simulation so tests can
// check it on hand-made inputs: the points of a cartesian product, the PSNR of an image
// against its golden, and the Pareto front of points on any number of axes (error and cost for
// the sweep; error, latency and area for the area study, `texsim pareto`).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "texsim/scene.hpp"

namespace texsim::sweep {

// Every combination of one index per axis (axis k has sizes[k] values), the first axis
// varying slowest: {2, 2} → {0,0} {0,1} {1,0} {1,1}. No axes → one empty combination.
std::vector<std::vector<std::size_t>> cartesian_product(const std::vector<std::size_t>& sizes);

// PSNR over the R, G and B channels of every pixel against a double golden, peak 255 (8-bit):
// PSNR = 20·log10(255) − 10·log10(MSE), MSE = Σ (c − g)² / (3 · pixels). Alpha is not counted.
class Psnr {
public:
    void add(const Rgba8& c, const std::array<double, 4>& golden);
    std::size_t samples() const { return samples_; } // channel values added (3 per pixel)
    double mse() const { return samples_ ? sum_sq_ / double(samples_) : 0.0; }
    // +infinity when the image equals its golden (MSE 0) or is empty.
    double db() const;

private:
    double sum_sq_ = 0;
    std::size_t samples_ = 0;
};

// 20·log10(255) − 10·log10(mse); +infinity for mse ≤ 0.
double psnr_db(double mse);

struct ParetoPoint {
    double error = 0; // lower is better
    double cost = 0;  // lower is better
};

// The indices of the points no other point dominates, each point a value per axis (every point
// as many; lower is better on each): another point dominates p when it is no worse on every axis
// and better on at least one. Sorted by the first axis, then the next, …, then index. Equal
// points are all on the front. A point with a NaN on any axis never is, and dominates nothing.
// std::invalid_argument when the points do not all have the same number of axes.
std::vector<std::size_t> pareto_front_axes(const std::vector<std::vector<double>>& points);

// The two-axis front of (error, cost) points: pareto_front_axes on (cost, error), so by ascending
// cost, then error, then index.
std::vector<std::size_t> pareto_front(const std::vector<ParetoPoint>& points);

} // namespace texsim::sweep
