#include "timing/tag_check.hpp"

namespace texsim::timing {

TagCheck::TagCheck(const StageTiming& timing, TimedFifo* in, TimedFifo* fragment_fifo,
                   TexelCache* cache, MemoryModel* memory)
    : timing_(timing), in_(in), fragments_(fragment_fifo), cache_(cache), memory_(memory) {
    stats_.name = "tag";
}

// step() at cycle τ depends on τ only through in_->front().visible ≤ τ (valid) and, for a line
// that misses, whether a miss slot is free at τ (one frees at the next arrival); a line that
// hits is checked at once. Only the tag check changes the cache and the memory.
std::uint64_t TagCheck::next_move(std::uint64_t tau, const TransactionPool& pool) {
    skipped_from_ = tau;
    if (!checking_) {
        // Counted as step() counts a cycle without a pixel: stall if its input is valid.
        skipped_count_ = &stats_.starve;
        if (!in_->has_entry()) return UINT64_MAX;
        const std::uint64_t visible = in_->front().visible;
        if (visible > tau) return visible; // it accepts, or starts stalling
        skipped_count_ = &stats_.stall;
        return fragments_->can_push_next() ? tau : UINT64_MAX;
    }
    if (next_line_ < line_count_) {
        skipped_count_ = &stats_.stall; // a miss waiting for a slot
        const std::uint64_t line = pool.at(seq_).work.lines[next_line_];
        if (cache_->probe(line).hit || memory_->can_request_at(tau)) return tau;
        return memory_->next_arrival_after(tau);
    }
    skipped_count_ = &stats_.busy; // done, waiting for room in the fragment FIFO
    return fragments_->can_push_next() ? tau : UINT64_MAX;
}

} // namespace texsim::timing
