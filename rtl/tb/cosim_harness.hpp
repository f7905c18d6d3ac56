// The co-simulation harness every RTL design shares (docs/rtl.md): it runs every pixel of
// every lookup of a scene through one Verilated design (a stage, or stages chained by FIFOs)
// and through the timing model's PipeStages of the same kinds (TimedFifos between them), fed
// by and feeding the same input and output FIFOs, and checks
//   - each output field the RTL hands on, bit for bit, against the model (through the C API);
//   - the cycle in which the RTL accepts and hands on each pixel, against the timing model's,
//     in three regimes: free-running (also latency and initiation interval = the timing
//     model's on every pixel: fixed, or the pixel's own for the filter's passes), seeded random
//     backpressure (the producer offers and the consumer takes with probability 1/2 each cycle, the
//     same draws for both) and heavy backpressure (a pixel offered every cycle, taken with
//     probability 1/4);
// and names a mismatch: scene, object, binding, pixel, field, the RTL's and the model's value.
// It writes the traces (--trace) and handshake waveforms (--vcd, for a window of pixels with
// --vcd-pixels; and the design's own signals where its build traces them) of docs/rtl.md. A design
// provides what differs: its Verilated ports (StageRtl) and its model calls (StageCosim).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "texsim/texsim.h"
#include "texsim/trace.hpp"
#include "timing/pipe_stage.hpp"
#include "timing/texel_cache.hpp"

namespace texsim::rtl {

// One lookup's Verilated stage, reset and loaded with the lookup's setup. Each cycle the
// harness calls drive() (clock low: the inputs, then the logic settles), reads the handshake
// and the outputs, then rise() (the clock edge).
class StageRtl {
public:
    virtual ~StageRtl() = default;
    // Pixel `seq` (x = seq mod width, y = seq / width) offered when in_valid, and out_ready.
    virtual void drive(bool in_valid, std::uint64_t seq, bool out_ready) = 0;
    virtual bool in_ready() const = 0;
    virtual bool out_valid() const = 0;
    // The output ports in the order of StageCosim::fields(), as the model's values (signed
    // fields sign-extended).
    virtual void outputs(std::int64_t* fields) const = 0;
    virtual void rise() = 0;
    // The design's own signals (Verilator --trace, in the builds rtl/CMakeLists.txt traces):
    // whether this build has them; trace_open() starts a VCD of them at `path`, trace_dump()
    // writes their values at VCD time `time`, trace_close() completes the file.
    virtual bool traces() const { return false; }
    virtual void trace_open(const std::string& path) { (void)path; }
    virtual void trace_dump(std::uint64_t time) { (void)time; }
    virtual void trace_close() {}
};

// What one stage's co-simulation provides (a stage alone, or stages chained with FIFOs).
class StageCosim {
public:
    virtual ~StageCosim() = default;
    virtual const char* tool() const = 0; // the executable, the prefix of its lines
    // The timing model's stages the RTL stands for, in order (FIFOs of timing.fifo_depth
    // between them, as in the timing model). Before a TexelRead, as in the timing model, sit
    // a FIFO, the tag check (its texel cache and memory, cold at each pass) and the fragment
    // FIFO (timing.fragment_fifo): the harness puts them there.
    virtual std::vector<timing::StageKind> kinds() const = 0;
    virtual const char* stage() const = 0;        // the first one's name: its input's VCD scope
    virtual const char* next_stage() const = 0;   // the stage after the last: the output FIFO's
                                                  // consumer's VCD scope
    virtual const char* output_stage() const = 0; // the last one's: the prefix of its fields
    virtual const char* trace_stage() const = 0;  // the trace's stage prefix ("persp")
    // The parameters the RTL was verilated with, "NAME=VALUE,…" (rtl/CMakeLists.txt's
    // RTL_PARAMETERS): the harness refuses to run (exit 2) when one differs from the knob it
    // stands for (rtl/tools/rtl_parameters.hpp).
    virtual const char* parameters() const = 0;
    virtual std::vector<trace::FieldSpec> fields() const = 0;
    // The hard cases the model's outputs are counted under ("behind the eye").
    virtual std::vector<std::string> tallies() const = 0;
    // The stage loaded with lookup (object, binding) of a width × height frame; null when the
    // object has no such lookup.
    virtual std::unique_ptr<StageRtl> open(texsim_model* model, int object, texsim_binding binding,
                                           int width, int height) = 0;
    // The model's output fields for pixel (x, y) of the lookup, in fields()'s order; returns
    // the tallies it counts under (bit i: tallies()[i]).
    virtual unsigned expected(texsim_model* model, int object, texsim_binding binding, int x, int y,
                              std::int64_t* fields) = 0;
    // What pixel `seq` of the lookup last opened asks of the timing model's stages whose cycles
    // depend on the pixel (the filter's passes; the tag check's and texel read's cache lines,
    // as TextureMemory::describe counts them); left as given (no work) by the stages whose
    // cycles do not.
    virtual void work(std::uint64_t seq, timing::PixelWork& w) const {
        (void)seq;
        (void)w;
    }
    // The lines the timing model's texel cache holds before each pass (a tag check's, above):
    // none unless the design's memory is one the timing model has only with a warm cache.
    virtual void warm(timing::TexelCache& cache) const { (void)cache; }
    // Whether the cycles are compared with the timing model's: not for a memory the timing
    // model does not have (the values still are).
    virtual bool cycles_compared() const { return true; }
};

// The command line of docs/rtl.md:
//   TOOL [--config FILE] [--seed N] [--max-report N] [--trace PREFIX]
//        [--vcd PREFIX [--vcd-pixels FIRST:LAST]] SCENE...
// Exit 0 when every field and cycle agrees, 1 on any difference, 2 on bad input.
int cosim_main(StageCosim& stage, int argc, char** argv);

// The low n bits of v; the n-bit two's complement v as a signed value.
std::uint64_t bits(std::int64_t v, int n);
std::int64_t sign_extend(std::uint64_t v, int n);

} // namespace texsim::rtl
