#include "timing/pipe_stage.hpp"

#include <algorithm>

namespace texsim::timing {

PipeStage::PipeStage(std::string name, StageKind kind, const StageTiming& timing, TimedFifo* in,
                     TimedFifo* out, bool freeform, int max_phong)
    : kind_(kind), work_(kind == StageKind::TexelRead                               ? Work::Lines
                         : kind == StageKind::Filter                                ? Work::Passes
                         : kind == StageKind::Perspective || kind == StageKind::Lod ? Work::Charged
                                                                                    : Work::Fixed),
      timing_(timing), in_(in), out_(out) {
    stats_.name = std::move(name);
    fixed_latency_ = latency(PixelWork{});
    // Pipeline registers: one per latency cycle (the filter: one per cycle of a pass), as many
    // as the longest latency of the pixels that pass.
    int regs = 1;
    const auto longest = [&](auto of) {
        int m = 0;
        for (VolumeMapping v : {VolumeMapping::Linear, VolumeMapping::Cylindrical,
                                VolumeMapping::Spherical, VolumeMapping::SphericalColatitude})
            m = std::max(m, of(v));
        return m;
    };
    switch (kind) {
    case StageKind::Perspective:
        regs = timing.perspective;
        if (freeform)
            regs =
                std::max(regs, longest([&](VolumeMapping v) { return timing.mapping_latency(v); }));
        break;
    case StageKind::Lod:
        regs = timing.lod;
        if (freeform)
            regs = std::max(
                regs, longest([&](VolumeMapping v) { return timing.surface_lod_latency(v); }));
        break;
    case StageKind::Address:
        regs = timing.address;
        break;
    case StageKind::TexelRead:
        regs = 1;
        break;
    case StageKind::Filter:
        regs = timing.filter_pass + (freeform ? max_phong : 0);
        break;
    case StageKind::Contour:
        regs = timing.contour;
        break;
    }
    capacity_ = std::size_t(std::max(1, regs));
    // One more slot than registers: a transaction may enter before the head leaves.
    std::size_t n = 1;
    while (n < capacity_ + 1) n *= 2;
    pipe_.resize(n);
    mask_ = n - 1;
}

int PipeStage::interval(const PixelWork& w) const {
    const PixelCharges c = timing_.charges(w.freeform, w.filter_passes);
    switch (kind_) {
    case StageKind::Perspective:
        return c.front_ii;
    case StageKind::TexelRead:
        return timing_.lines_interval(w.lines.size());
    case StageKind::Filter:
        return std::max(timing_.filter_interval(c.filter_passes), c.phong_ii);
    default:
        return 1;
    }
}

int PipeStage::latency(const PixelWork& w) const {
    const PixelCharges c = timing_.charges(w.freeform, w.filter_passes);
    switch (kind_) {
    case StageKind::Perspective:
        return c.front_latency;
    case StageKind::Lod:
        return c.lod_latency;
    case StageKind::Address:
        return timing_.address;
    case StageKind::TexelRead:
        return timing_.lines_interval(w.lines.size());
    case StageKind::Filter:
        return timing_.filter_pass + interval(w) - 1 + c.filter_extra_latency;
    case StageKind::Contour:
        return timing_.contour;
    }
    return 1;
}

// What step() does at cycle τ depends on τ only through front().eligible ≤ τ (the head may
// leave, or is blocked), in_->front().visible ≤ τ and τ ≥ next_accept_ (it may accept); the
// rest is its own state and its FIFOs'.
std::uint64_t PipeStage::next_move(std::uint64_t tau) {
    const bool out_free = out_ == nullptr || out_->can_push_next();
    skipped_from_ = tau;
    std::uint64_t e = UINT64_MAX;
    if (size_ != 0) {
        if (front().eligible > tau)
            e = front().eligible; // it leaves, or starts being blocked (a stall)
        else if (out_free)
            e = tau; // it leaves at τ
    }
    if (e != tau && in_->has_entry() && size_ < capacity_)
        e = std::min(e, std::max({tau, in_->front().visible, next_accept_}));
    // What step() counts in a cycle in which nothing moves.
    if (size_ != 0 && front().eligible <= tau && !out_free)
        skipped_count_ = &stats_.stall; // blocked
    else if (size_ != 0)
        skipped_count_ = &stats_.busy;
    else if (in_->has_entry())
        skipped_count_ = &stats_.stall;
    else
        skipped_count_ = &stats_.starve;
    return e;
}

} // namespace texsim::timing
