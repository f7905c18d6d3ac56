#include "timing/pipe_stage.hpp"

#include <algorithm>

namespace texsim::timing {

PipeStage::PipeStage(std::string name, StageKind kind, const StageTiming& timing, TimedFifo* in,
                     TimedFifo* out)
    : kind_(kind), timing_(timing), in_(in), out_(out) {
    stats_.name = std::move(name);
    // Pipeline registers: one per latency cycle (the filter: one per cycle of a pass).
    int regs = 1;
    switch (kind) {
    case StageKind::Perspective:
        regs = timing.perspective;
        break;
    case StageKind::Lod:
        regs = timing.lod;
        break;
    case StageKind::Address:
        regs = timing.address;
        break;
    case StageKind::TexelRead:
        regs = 1;
        break;
    case StageKind::Filter:
        regs = timing.filter_pass;
        break;
    case StageKind::Contour:
        regs = timing.contour;
        break;
    }
    capacity_ = std::size_t(std::max(1, regs));
}

int PipeStage::interval(const Transaction& x) const {
    switch (kind_) {
    case StageKind::TexelRead:
        return timing_.lines_interval(int(x.work.lines.size()));
    case StageKind::Filter:
        return timing_.filter_interval(x.work.filter_passes);
    default:
        return 1;
    }
}

int PipeStage::latency(const Transaction& x) const {
    switch (kind_) {
    case StageKind::Perspective:
        return timing_.perspective;
    case StageKind::Lod:
        return timing_.lod;
    case StageKind::Address:
        return timing_.address;
    case StageKind::TexelRead:
        return timing_.lines_interval(int(x.work.lines.size()));
    case StageKind::Filter:
        return timing_.filter_latency(x.work.filter_passes);
    case StageKind::Contour:
        return timing_.contour;
    }
    return 1;
}

void PipeStage::step(std::uint64_t t, TransactionPool& pool, const Retire& retire,
                     StageSignals& sig, CycleSignals& cycle) {
    const bool out_free = out_ == nullptr || out_->can_push();
    const bool head_leaves = !pipe_.empty() && pipe_.front().eligible <= t && out_free;
    const bool room = pipe_.size() - (head_leaves ? 1 : 0) < capacity_;
    const bool ready = room && t >= next_accept_;
    sig.valid = in_->can_pop(t);
    sig.ready = ready;
    if (in_->has_entry()) {
        const Transaction& x = pool.at(in_->front().seq);
        sig.x = x.result.x;
        sig.y = x.result.y;
    }
    bool accepted = false;
    if (sig.valid && ready) {
        const std::uint64_t seq = in_->pop().seq;
        const Transaction& x = pool.at(seq);
        const int ii = interval(x);
        pipe_.push_back({seq, t + std::uint64_t(latency(x)) - 1});
        next_accept_ = t + std::uint64_t(ii);
        ++stats_.transactions;
        stats_.issue_cycles += std::uint64_t(ii);
        if (kind_ == StageKind::Filter) cycle.filter_level = x.work.level;
        accepted = true;
    }
    bool blocked = false, pushed = false;
    if (!pipe_.empty() && pipe_.front().eligible <= t) {
        if (out_ == nullptr) {
            retire(pipe_.front().seq, t);
            pipe_.pop_front();
            pushed = true;
        } else if (out_->can_push()) {
            out_->push({pipe_.front().seq, t + 1});
            pipe_.pop_front();
            pushed = true;
        } else {
            blocked = true; // output FIFO full
        }
    }
    if (blocked)
        ++stats_.stall;
    else if (accepted || pushed || !pipe_.empty())
        ++stats_.busy;
    else if (in_->has_entry())
        ++stats_.stall; // its input is there but not yet usable (texels in flight)
    else
        ++stats_.starve;
}

} // namespace texsim::timing
