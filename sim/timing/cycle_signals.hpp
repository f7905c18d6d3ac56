// The handshake and data signals of one cycle, for waveform dumps (VCD) and other observers.
// The model fills them as it steps; observers sit beside the model, not inside its logic.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace texsim::timing {

// The input handshake of one stage: valid = an entry is poppable from its input FIFO, ready =
// the stage would accept one this cycle; x, y of the entry at the FIFO's head (−1 if none).
struct StageSignals {
    bool valid = false, ready = false;
    int x = -1, y = -1;
};

// A stage's input handshake this cycle, and the x, y of the pixel at its input FIFO's head.
template <class Fifo, class Pool>
void record_input(StageSignals& s, bool valid, bool ready, const Fifo& in, const Pool& pool) {
    s.valid = valid;
    s.ready = ready;
    if (in.has_entry()) {
        const auto& x = pool.at(in.front().seq);
        s.x = x.x;
        s.y = x.y;
    }
}

struct CycleSignals {
    std::uint64_t cycle = 0;
    std::vector<StageSignals> stages; // in TimingModel::stage_names() order
    bool tag_done = false;            // the tag check finished a pixel this cycle
    bool tag_hit = false;             // … and all its lines hit
    int misses = 0;                   // lines requested from memory this cycle
    int outstanding = 0;              // misses in flight
    int fragment_fifo = 0;            // entries in the fragment FIFO
    int filter_level = -1;            // fine level of the pixel the filter accepted (−1 none)
    bool retire = false;              // a pixel left the unit
};

class CycleObserver {
public:
    virtual ~CycleObserver() = default;
    virtual void begin(const std::vector<std::string>& stage_names) = 0;
    virtual void cycle(const CycleSignals& s) = 0;
    virtual void end(std::uint64_t /*cycles*/) {}
};

} // namespace texsim::timing
