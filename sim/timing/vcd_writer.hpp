// IEEE 1364 value change dump (VCD) of the timing model's handshakes, for GTKWave.
//
// VcdWriter is the file format: declare scalar and vector variables in scopes, then dump
// value changes by time. VcdObserver is a CycleObserver that records, for a window of cycles
// [first, last], each stage's valid and ready, the x and y of the pixel at its input, and the
// tag check's hit, the misses requested, the misses outstanding, the fragment FIFO occupancy,
// the filter's level and retirements. Values are dumped only when they change (all of them at
// the first cycle of the window, in $dumpvars). One VCD time unit is one cycle ($timescale
// 1 ns: a 1 GHz clock).
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "testbench/pending_file.hpp"
#include "timing/cycle_signals.hpp"

namespace texsim::timing {

class VcdWriter {
public:
    // Opens a PendingFile's temporary (PATH.tmp.<pid>, the output rules of
    // testbench/pending_file.hpp); seal() completes it, publish() moves it onto PATH. InputError
    // if it cannot be created, written or published; destroyed unpublished, it removes the
    // temporary.
    explicit VcdWriter(const std::string& path);
    ~VcdWriter();
    VcdWriter(const VcdWriter&) = delete;
    VcdWriter& operator=(const VcdWriter&) = delete;

    void begin_scope(const std::string& name);
    void end_scope();
    // A wire of `width` bits (1 = scalar); returns its handle.
    int add_wire(const std::string& name, int width);
    void end_definitions();

    // Sets a value at `time` (non-decreasing); written only if it changed, all at the first
    // time (the $dumpvars block).
    void set(std::uint64_t time, int wire, std::uint64_t value);
    void seal();
    void publish() { file_.publish(); }
    PendingFile& file() { return file_; }

    static std::string identifier(int index); // printable ASCII 33–126, base 94

private:
    void write_value(int wire, std::uint64_t value);
    struct Wire {
        std::string id;
        int width;
        std::uint64_t value = 0;
        bool dumped = false;
    };
    PendingFile file_;
    std::ofstream out_;
    std::vector<Wire> wires_;
    bool in_dumpvars_ = false, any_time_ = false;
    std::uint64_t time_ = 0;
};

// The names every texsim waveform uses, so that the timing model's VCD and an RTL's open side
// by side: a top scope "texsim" with the clock "clk", and per stage a scope of its name with
// the input handshake valid, ready and the x, y of the pixel offered (0xffff: none).
int begin_texsim_scope(VcdWriter& vcd); // returns the clock wire
struct HandshakeWires {
    int valid = 0, ready = 0, x = 0, y = 0;
};
HandshakeWires add_handshake_wires(VcdWriter& vcd, const std::string& stage);
// x, y < 0: no pixel.
void set_handshake(VcdWriter& vcd, std::uint64_t time, const HandshakeWires& w, bool valid,
                   bool ready, std::int64_t x, std::int64_t y);

class VcdObserver : public CycleObserver {
public:
    VcdObserver(const std::string& path, std::uint64_t first, std::uint64_t last);
    void begin(const std::vector<std::string>& stage_names) override;
    void cycle(const CycleSignals& s) override;
    void end(std::uint64_t cycles) override;    // seals the VCD
    PendingFile& file() { return vcd_.file(); } // published by the caller with the frame

private:
    VcdWriter vcd_;
    std::uint64_t first_, last_;
    std::vector<HandshakeWires> stages_;
    int clock_ = 0, tag_done_ = 0, tag_hit_ = 0, misses_ = 0, outstanding_ = 0, fragments_ = 0,
        level_ = 0, retire_ = 0;
};

} // namespace texsim::timing
