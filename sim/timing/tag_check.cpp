#include "timing/tag_check.hpp"

#include <algorithm>

namespace texsim::timing {

TagCheck::TagCheck(const StageTiming& timing, TimedFifo* in, TimedFifo* fragment_fifo,
                   TexelCache* cache, MemoryModel* memory)
    : timing_(timing), in_(in), fragments_(fragment_fifo), cache_(cache), memory_(memory) {
    stats_.name = "tag";
}

void TagCheck::step(std::uint64_t t, TransactionPool& pool, StageSignals& sig,
                    CycleSignals& cycle) {
    sig.valid = in_->can_pop(t);
    sig.ready = !current_ && fragments_->can_push();
    if (in_->has_entry()) {
        const Transaction& x = pool.at(in_->front().seq);
        sig.x = x.result.x;
        sig.y = x.result.y;
    }
    bool accepted = false;
    if (sig.valid && sig.ready) {
        Checking c;
        c.seq = in_->pop().seq;
        c.ready = t + 1;
        const Transaction& x = pool.at(c.seq);
        ++stats_.transactions;
        stats_.issue_cycles += std::uint64_t(timing_.lines_interval(int(x.work.lines.size())));
        current_ = c;
        accepted = true;
    }
    if (!current_) {
        // Input waiting while the fragment FIFO is full is a stall; no input is starvation.
        ++(sig.valid ? stats_.stall : stats_.starve);
        return;
    }
    Checking& c = *current_;
    Transaction& x = pool.at(c.seq);
    bool waiting_for_slot = false;
    for (int port = 0; port < timing_.cache_ports && c.next_line < x.work.lines.size(); ++port) {
        const std::uint64_t line = x.work.lines[c.next_line];
        const TexelCache::Probe p = cache_->probe(line);
        if (p.hit) {
            cache_->access(line, 0);
            c.ready = std::max(c.ready, p.ready);
        } else {
            if (!memory_->can_request(t)) {
                waiting_for_slot = true;
                break;
            }
            const std::uint64_t arrival = memory_->request(t);
            cache_->access(line, arrival);
            c.ready = std::max(c.ready, arrival);
            c.all_hits = false;
            ++cycle.misses;
        }
        ++c.next_line;
    }
    if (c.next_line == x.work.lines.size() && fragments_->can_push()) {
        fragments_->push({c.seq, c.ready});
        x.all_hits = c.all_hits;
        cycle.tag_done = true;
        cycle.tag_hit = c.all_hits;
        current_.reset();
        ++stats_.busy;
        return;
    }
    ++((waiting_for_slot && !accepted) ? stats_.stall : stats_.busy);
}

} // namespace texsim::timing
