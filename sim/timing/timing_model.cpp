#include "timing/timing_model.hpp"

#include <algorithm>
#include <optional>

namespace texsim::timing {

TimingModel::TimingModel(const HardwareConfig& cfg, bool contour_stage)
    : timing_(stage_timing(cfg)),
      cache_(cfg.cache_size_kib * 1024, int(cfg.cache_ways), int(cfg.cache_line_bytes)),
      memory_(timing_.memory_latency, timing_.line_transfer, timing_.max_outstanding,
              int(cfg.cache_line_bytes)),
      contour_stage_(contour_stage) {
    const std::vector<std::string> names = stage_names();
    // FIFO k sits between stage k and stage k+1; the one into "read" is the fragment FIFO.
    for (std::size_t k = 0; k + 1 < names.size(); ++k) {
        const bool fragment = names[k + 1] == "read";
        fifos_.push_back(
            std::make_unique<TimedFifo>(fragment ? timing_.fragment_fifo : timing_.fifo_depth));
        fifo_names_.push_back(fragment ? "fragment" : names[k] + "->" + names[k + 1]);
    }
    auto fifo = [&](std::size_t k) { return k < fifos_.size() ? fifos_[k].get() : nullptr; };
    const StageKind front[] = {StageKind::Perspective, StageKind::Lod, StageKind::Address};
    for (std::size_t k = 0; k < 3; ++k)
        pipes_.push_back(
            std::make_unique<PipeStage>(names[k + 1], front[k], timing_, fifo(k), fifo(k + 1)));
    tag_ = std::make_unique<TagCheck>(timing_, fifo(3), fifo(4), &cache_, &memory_);
    back_.push_back(
        std::make_unique<PipeStage>("read", StageKind::TexelRead, timing_, fifo(4), fifo(5)));
    back_.push_back(
        std::make_unique<PipeStage>("filter", StageKind::Filter, timing_, fifo(5), fifo(6)));
    if (contour_stage_)
        back_.push_back(
            std::make_unique<PipeStage>("contour", StageKind::Contour, timing_, fifo(6), fifo(7)));
}

std::vector<std::string> TimingModel::stage_names() const {
    std::vector<std::string> n = {"raster", "perspective", "lod",   "address",
                                  "tag",    "read",        "filter"};
    if (contour_stage_) n.push_back("contour");
    return n;
}

std::uint64_t TimingModel::unloaded_latency(const Transaction& x) const {
    std::uint64_t l = 0;
    for (const auto& p : pipes_) l += std::uint64_t(p->latency(x));
    l += std::uint64_t(timing_.lines_interval(int(x.work.lines.size()))); // tag
    for (const auto& p : back_) l += std::uint64_t(p->latency(x));
    return l;
}

TimingStats TimingModel::run(const Source& source, const Sink& sink) {
    TransactionPool pool;
    TimingStats stats;
    StageStats raster;
    raster.name = "raster";
    bool pending = false; // the pool's next slot holds a pixel the raster has not issued
    bool source_done = false;
    std::uint64_t last_retire = 0;
    CycleSignals sig;
    sig.stages.resize(stage_names().size());
    if (observer_) observer_->begin(stage_names());

    const PipeStage::Retire retire = [&](std::uint64_t seq, std::uint64_t t) {
        Transaction& x = pool.front(seq);
        x.retire = t;
        last_retire = t;
        stats.latency.add(t - x.issue);
        stats.filter_passes += std::uint64_t(x.work.filter_passes);
        ++stats.pixels;
        sig.retire = true;
        sink(std::move(x));
        pool.pop_front();
    };

    for (std::uint64_t t = 0;; ++t) {
        if (!pending && !source_done) {
            // The source fills the pool's next slot in place (these transactions are large).
            Transaction& x = pool.fresh_next();
            if (source(x))
                pending = true;
            else
                source_done = true;
        }
        if (source_done && !pending && pool.empty()) break;
        for (auto& f : fifos_) f->begin_cycle();
        {
            // A fresh record each cycle, reusing the stage array (no allocation per cycle).
            std::vector<StageSignals> stages = std::move(sig.stages);
            std::fill(stages.begin(), stages.end(), StageSignals{});
            sig = CycleSignals{};
            sig.cycle = t;
            sig.stages = std::move(stages);
        }
        // Downstream first; with registered FIFO flags the order does not change the result.
        const std::size_t n_back = back_.size();
        for (std::size_t k = n_back; k-- > 0;)
            back_[k]->step(t, pool, retire, sig.stages[5 + k], sig);
        tag_->step(t, pool, sig.stages[4], sig);
        for (std::size_t k = 3; k-- > 0;) pipes_[k]->step(t, pool, retire, sig.stages[1 + k], sig);
        // Raster: one pixel per cycle into the unit.
        StageSignals& rs = sig.stages[0];
        rs.valid = pending;
        rs.ready = fifos_[0]->can_push();
        if (pending) {
            rs.x = pool.next().result.x;
            rs.y = pool.next().result.y;
        }
        if (pending && rs.ready) {
            pool.next().issue = t;
            const Transaction& x = pool.commit_next();
            fifos_[0]->push({x.seq, t + 1});
            pending = false;
            ++raster.busy;
            ++raster.transactions;
            ++raster.issue_cycles;
        } else {
            ++(pending ? raster.stall : raster.starve);
        }
        sig.outstanding = memory_.outstanding(t);
        sig.fragment_fifo = int(fifos_[4]->size());
        if (observer_) observer_->cycle(sig);
        for (auto& f : fifos_) f->end_cycle();
    }
    stats.cycles = stats.pixels ? last_retire + 1 : 0;
    stats.stages.push_back(raster);
    for (const auto& p : pipes_) stats.stages.push_back(p->stats());
    stats.stages.push_back(tag_->stats());
    for (const auto& p : back_) stats.stages.push_back(p->stats());
    for (std::size_t k = 0; k < fifos_.size(); ++k)
        stats.fifos.push_back({fifo_names_[k], fifos_[k]->depth(), fifos_[k]->full_cycles()});
    stats.cache_hits = cache_.hits();
    stats.cache_misses = cache_.misses();
    stats.memory_requests = memory_.requests();
    stats.bytes_read = memory_.bytes_read();
    if (observer_) observer_->end(stats.cycles);
    return stats;
}

} // namespace texsim::timing
