#include "timing/timing_model.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace texsim::timing {

namespace {

std::vector<std::string> names_of(bool contour_stage) {
    std::vector<std::string> n = {"raster", "perspective", "lod",   "address",
                                  "tag",    "read",        "filter"};
    if (contour_stage) n.push_back("contour");
    return n;
}

// FIFO k sits between stage k and stage k+1; the one into "read" is the fragment FIFO.
std::vector<TimedFifo> make_fifos(const StageTiming& timing, bool contour_stage) {
    const std::vector<std::string> names = names_of(contour_stage);
    std::vector<TimedFifo> f;
    for (std::size_t k = 0; k + 1 < names.size(); ++k)
        f.emplace_back(names[k + 1] == "read" ? timing.fragment_fifo : timing.fifo_depth);
    return f;
}

} // namespace

TimingModel::TimingModel(const HardwareConfig& cfg, bool contour_stage, bool freeform,
                         int max_phong)
    : timing_(stage_timing(cfg)),
      cache_(cfg.cache_size_kib * 1024, int(cfg.cache_ways), int(cfg.cache_line_bytes)),
      memory_(timing_.memory_latency, timing_.line_transfer, timing_.max_outstanding,
              int(cfg.cache_line_bytes)),
      contour_stage_(contour_stage), fifos_(make_fifos(timing_, contour_stage)),
      tag_(timing_, &fifos_[3], &fifos_[4], &cache_, &memory_) {
    const std::vector<std::string> names = stage_names();
    for (std::size_t k = 0; k + 1 < names.size(); ++k)
        fifo_names_.push_back(names[k + 1] == "read" ? "fragment" : names[k] + "->" + names[k + 1]);
    auto fifo = [&](std::size_t k) { return k < fifos_.size() ? &fifos_[k] : nullptr; };
    const StageKind front[] = {StageKind::Perspective, StageKind::Lod, StageKind::Address};
    pipes_.reserve(6);
    for (std::size_t k = 0; k < 3; ++k)
        pipes_.emplace_back(names[k + 1], front[k], timing_, fifo(k), fifo(k + 1), freeform);
    pipes_.emplace_back("read", StageKind::TexelRead, timing_, fifo(4), fifo(5));
    pipes_.emplace_back("filter", StageKind::Filter, timing_, fifo(5), fifo(6), freeform,
                        max_phong);
    if (contour_stage_)
        pipes_.emplace_back("contour", StageKind::Contour, timing_, fifo(6), fifo(7));
    for (int n = 0; n <= LineList::kCapacity; ++n) {
        lines_ii_[std::size_t(n)] = timing_.lines_interval(n);
        filter_ii_[std::size_t(n)] = timing_.filter_interval(n);
    }
    // run_cycles() steps them with these template arguments.
    using W = PipeStage::Work;
    const W work[] = {W::Charged, W::Charged, W::Fixed, W::Lines, W::Passes, W::Fixed};
    for (std::size_t k = 0; k < pipes_.size(); ++k)
        if (pipes_[k].work() != work[k] || pipes_[k].last() != (k + 1 == pipes_.size()))
            throw std::logic_error("timing: stage " + std::to_string(k) + " out of place");
}

std::vector<std::string> TimingModel::stage_names() const {
    return names_of(contour_stage_);
}

std::uint64_t TimingModel::unloaded_latency(const PixelWork& w) const {
    // The stages' latencies of this pixel (PipeStage::latency charges its free-form work).
    std::uint64_t l = std::uint64_t(timing_.lines_interval(w.lines.size())); // tag
    for (const PipeStage& p : pipes_) l += std::uint64_t(p.latency(w));
    return l;
}

std::size_t TimingModel::max_in_flight() const {
    std::size_t n = 1; // the tag check
    for (const TimedFifo& f : fifos_) n += std::size_t(f.depth());
    for (const PipeStage& p : pipes_) n += p.capacity();
    return n;
}

TimingStats TimingModel::run(const Source& source, const Sink& sink) {
    if (observer_) return run_cycles<true, false>(source, sink);
    return skip_idle_ ? run_cycles<false, true>(source, sink)
                      : run_cycles<false, false>(source, sink);
}

template <bool kObserve, bool kSkipIdle>
TimingStats TimingModel::run_cycles(const Source& source, const Sink& sink) {
    static_assert(!(kObserve && kSkipIdle), "an observer sees every cycle of every stage");
    TransactionPool pool(max_in_flight());
    TimingStats stats;
    StageStats raster;
    raster.name = "raster";
    bool pending = false; // the pool's next slot holds a pixel the raster has not issued
    bool source_done = false;
    std::uint64_t last_retire = 0;
    CycleSignals sig;
    if constexpr (kObserve) {
        sig.stages.resize(stage_names().size());
        observer_->begin(stage_names());
    }
    const auto retire = [&](std::uint64_t seq, std::uint64_t t) {
        TimedPixel& x = pool.front(seq);
        x.retire = t;
        last_retire = t;
        stats.latency.add(t - x.issue);
        stats.filter_passes += std::uint64_t(x.work.filter_passes);
        ++stats.pixels;
        if constexpr (kObserve) sig.retire = true;
        if (sink) sink(x);
        pool.pop_front();
    };
    const std::size_t n_pipes = pipes_.size();
    // Stage k's signals (stage_names() order), or none without an observer.
    const auto stage_sig = [&](std::size_t k) -> StageSignals* {
        if constexpr (kObserve)
            return &sig.stages[k];
        else
            return nullptr;
    };
    // Cycles in a row in which nothing moved. Filter-bound, every other cycle is such a cycle;
    // a longer run (a memory wait) is worth looking for a jump.
    int idle_run = 0;
    std::uint64_t t = 0;
    for (;; ++t) {
        if (!pending && !source_done) {
            // The source fills the pool's next slot in place.
            TimedPixel& x = pool.fresh_next();
            if (source(x))
                pending = true;
            else
                source_done = true;
        }
        if (source_done && !pending && pool.empty()) break;
        if constexpr (kSkipIdle) {
            if (idle_run >= 2 && !(pending && fifos_[0].can_push(t))) {
                // Nothing moved for two cycles and the raster cannot issue: jump to the first
                // cycle at which a stage can move, counting the cycles before it as their
                // steps would.
                std::uint64_t next = tag_.next_move(t, pool);
                for (PipeStage& p : pipes_) next = std::min(next, p.next_move(t));
                if (next == UINT64_MAX) throw std::logic_error("timing: no stage can ever move");
                if (next > t) {
                    for (PipeStage& p : pipes_) p.count_skipped(next);
                    tag_.count_skipped(next);
                    (pending ? raster.stall : raster.starve) += next - t;
                    t = next;
                }
            }
        }
        if constexpr (kObserve) {
            std::fill(sig.stages.begin(), sig.stages.end(), StageSignals{});
            sig.cycle = t;
            sig.tag_done = sig.tag_hit = sig.retire = false;
            sig.misses = sig.outstanding = sig.fragment_fifo = 0;
            sig.filter_level = -1;
        }
        // Downstream first; with registered FIFO flags the order does not change the result.
        // Each stage's step is its own instance (kWork, kLast; checked in the constructor).
        using W = PipeStage::Work;
        int did = 0;
        if (contour_stage_) {
            did |= pipes_[5].step<kObserve, W::Fixed, true>(t, pool, retire, stage_sig(7), &sig);
            did |= pipes_[4].step<kObserve, W::Passes, false>(t, pool, retire, stage_sig(6), &sig);
        } else {
            did |= pipes_[4].step<kObserve, W::Passes, true>(t, pool, retire, stage_sig(6), &sig);
        }
        did |= pipes_[3].step<kObserve, W::Lines, false>(t, pool, retire, stage_sig(5), &sig);
        did |= tag_.step<kObserve>(t, pool, stage_sig(4), &sig);
        did |= pipes_[2].step<kObserve, W::Fixed, false>(t, pool, retire, stage_sig(3), &sig);
        did |= pipes_[1].step<kObserve, W::Charged, false>(t, pool, retire, stage_sig(2), &sig);
        did |= pipes_[0].step<kObserve, W::Charged, false>(t, pool, retire, stage_sig(1), &sig);
        // Raster: one pixel per cycle into the unit.
        const bool raster_ready = fifos_[0].can_push(t);
        if constexpr (kObserve) {
            StageSignals& rs = sig.stages[0];
            rs.valid = pending;
            rs.ready = raster_ready;
            if (pending) {
                rs.x = pool.next().x;
                rs.y = pool.next().y;
            }
        }
        if (pending && raster_ready) {
            TimedPixel& x = pool.commit_next();
            x.issue = t;
            x.lines_ii = lines_ii_[std::size_t(x.work.lines.size())];
            if (!x.work.freeform.present) {
                const int passes = x.work.filter_passes;
                x.filter_ii = passes >= 0 && passes <= LineList::kCapacity
                                  ? filter_ii_[std::size_t(passes)]
                                  : timing_.filter_interval(passes);
                x.front_ii = 1;
                x.front_latency = timing_.perspective;
                x.lod_latency = timing_.lod;
                x.filter_extra_latency = 0;
            } else {
                const PixelCharges c = timing_.charges(x.work.freeform, x.work.filter_passes);
                x.filter_ii = std::max(timing_.filter_interval(c.filter_passes), c.phong_ii);
                x.front_ii = c.front_ii;
                x.front_latency = c.front_latency;
                x.lod_latency = c.lod_latency;
                x.filter_extra_latency = c.filter_extra_latency;
            }
            fifos_[0].push({x.seq, t + 1}, t);
            pending = false;
            did = 1;
            ++raster.busy;
            ++raster.transactions;
            ++raster.issue_cycles;
        } else {
            ++(pending ? raster.stall : raster.starve);
        }
        idle_run = did != 0 ? 0 : idle_run + 1;
        if constexpr (kObserve) {
            sig.outstanding = memory_.outstanding(t);
            sig.fragment_fifo = int(fifos_[4].size());
            observer_->cycle(sig);
        }
    }
    stats.cycles = stats.pixels ? last_retire + 1 : 0;
    stats.stages.push_back(raster);
    for (std::size_t k = 0; k < n_front_; ++k) stats.stages.push_back(pipes_[k].stats());
    stats.stages.push_back(tag_.stats());
    for (std::size_t k = n_front_; k < n_pipes; ++k) stats.stages.push_back(pipes_[k].stats());
    for (std::size_t k = 0; k < fifos_.size(); ++k)
        stats.fifos.push_back({fifo_names_[k], fifos_[k].depth(), fifos_[k].full_cycles(t)});
    stats.cache_hits = cache_.hits();
    stats.cache_misses = cache_.misses();
    stats.memory_requests = memory_.requests();
    stats.bytes_read = memory_.bytes_read();
    if constexpr (kObserve) observer_->end(stats.cycles);
    return stats;
}

} // namespace texsim::timing
