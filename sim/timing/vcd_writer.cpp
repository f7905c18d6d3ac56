#include "timing/vcd_writer.hpp"

#include <cstdio>
#include <unistd.h>

#include "texsim/error.hpp"

namespace texsim::timing {

VcdWriter::VcdWriter(const std::string& path) : file_(path) {
    out_.open(file_.tmp(), std::ios::binary);
    if (!out_) throw InputError(file_.path(), "cannot create the VCD file");
    out_ << "$date texsim timing model $end\n"
         << "$version texsim " << TEXSIM_VERSION << " $end\n"
         << "$timescale 1 ns $end\n";
}

VcdWriter::~VcdWriter() {
    out_.close(); // before file_ removes an unpublished temporary
}

std::string VcdWriter::identifier(int index) {
    std::string id;
    do {
        id.push_back(char(33 + index % 94));
        index /= 94;
    } while (index > 0);
    return id;
}

void VcdWriter::begin_scope(const std::string& name) {
    out_ << "$scope module " << name << " $end\n";
}
void VcdWriter::end_scope() {
    out_ << "$upscope $end\n";
}

int VcdWriter::add_wire(const std::string& name, int width) {
    const int index = int(wires_.size());
    wires_.push_back({identifier(index), width});
    out_ << "$var wire " << width << " " << wires_.back().id << " " << name;
    if (width > 1) out_ << " [" << width - 1 << ":0]";
    out_ << " $end\n";
    return index;
}

void VcdWriter::end_definitions() {
    out_ << "$enddefinitions $end\n";
}

void VcdWriter::write_value(int wire, std::uint64_t value) {
    const Wire& w = wires_[std::size_t(wire)];
    if (w.width == 1) {
        out_ << (value & 1 ? '1' : '0') << w.id << "\n";
        return;
    }
    out_ << 'b';
    bool started = false;
    for (int b = w.width - 1; b >= 0; --b) {
        const bool bit = (value >> b) & 1;
        if (bit) started = true;
        if (started || b == 0) out_ << (bit ? '1' : '0');
    }
    out_ << ' ' << w.id << "\n";
}

void VcdWriter::set(std::uint64_t time, int wire, std::uint64_t value) {
    Wire& w = wires_[std::size_t(wire)];
    if (w.width < 64) value &= (std::uint64_t(1) << w.width) - 1;
    if (!any_time_) {
        out_ << "#" << time << "\n$dumpvars\n";
        in_dumpvars_ = true;
        any_time_ = true;
        time_ = time;
    } else if (time != time_) {
        if (in_dumpvars_) {
            // Variables not set at the first time start as 0.
            for (std::size_t k = 0; k < wires_.size(); ++k)
                if (!wires_[k].dumped) {
                    write_value(int(k), 0);
                    wires_[k].dumped = true;
                }
            out_ << "$end\n";
            in_dumpvars_ = false;
        }
        out_ << "#" << time << "\n";
        time_ = time;
    }
    if (w.dumped && w.value == value) return;
    w.value = value;
    w.dumped = true;
    write_value(wire, value);
}

void VcdWriter::seal() {
    if (in_dumpvars_) {
        for (std::size_t k = 0; k < wires_.size(); ++k)
            if (!wires_[k].dumped) write_value(int(k), 0);
        out_ << "$end\n";
        in_dumpvars_ = false;
    }
    out_ << "#" << (any_time_ ? time_ + 1 : 0) << "\n";
    out_.close();
    if (!out_) throw InputError(file_.path(), "cannot write the VCD file");
}

int begin_texsim_scope(VcdWriter& vcd) {
    vcd.begin_scope("texsim");
    return vcd.add_wire("clk", 1);
}

HandshakeWires add_handshake_wires(VcdWriter& vcd, const std::string& stage) {
    vcd.begin_scope(stage);
    HandshakeWires w;
    w.valid = vcd.add_wire("valid", 1);
    w.ready = vcd.add_wire("ready", 1);
    w.x = vcd.add_wire("x", 16);
    w.y = vcd.add_wire("y", 16);
    vcd.end_scope();
    return w;
}

void set_handshake(VcdWriter& vcd, std::uint64_t time, const HandshakeWires& w, bool valid,
                   bool ready, std::int64_t x, std::int64_t y) {
    vcd.set(time, w.valid, valid);
    vcd.set(time, w.ready, ready);
    vcd.set(time, w.x, x < 0 ? 0xffff : std::uint64_t(x));
    vcd.set(time, w.y, y < 0 ? 0xffff : std::uint64_t(y));
}

VcdObserver::VcdObserver(const std::string& path, std::uint64_t first, std::uint64_t last)
    : vcd_(path), first_(first), last_(last) {}

void VcdObserver::begin(const std::vector<std::string>& stage_names) {
    clock_ = begin_texsim_scope(vcd_);
    for (const std::string& n : stage_names) stages_.push_back(add_handshake_wires(vcd_, n));
    vcd_.begin_scope("cache");
    tag_done_ = vcd_.add_wire("tag_done", 1);
    tag_hit_ = vcd_.add_wire("hit", 1);
    misses_ = vcd_.add_wire("misses", 8);
    outstanding_ = vcd_.add_wire("outstanding", 16);
    fragments_ = vcd_.add_wire("fragment_fifo", 16);
    vcd_.end_scope();
    level_ = vcd_.add_wire("filter_level", 4);
    retire_ = vcd_.add_wire("retire", 1);
    vcd_.end_scope();
    vcd_.end_definitions();
}

void VcdObserver::cycle(const CycleSignals& s) {
    if (s.cycle < first_ || s.cycle > last_) return;
    // Two VCD times per cycle: the clock rises at 2t (values change) and falls at 2t + 1.
    const std::uint64_t t = 2 * s.cycle;
    vcd_.set(t, clock_, 1);
    for (std::size_t k = 0; k < stages_.size() && k < s.stages.size(); ++k) {
        const StageSignals& g = s.stages[k];
        set_handshake(vcd_, t, stages_[k], g.valid, g.ready, g.x, g.y);
    }
    vcd_.set(t, tag_done_, s.tag_done);
    vcd_.set(t, tag_hit_, s.tag_hit);
    vcd_.set(t, misses_, std::uint64_t(s.misses));
    vcd_.set(t, outstanding_, std::uint64_t(s.outstanding));
    vcd_.set(t, fragments_, std::uint64_t(s.fragment_fifo));
    vcd_.set(t, level_, std::uint64_t(s.filter_level < 0 ? 0xf : s.filter_level));
    vcd_.set(t, retire_, s.retire);
    vcd_.set(t + 1, clock_, 0);
}

void VcdObserver::end(std::uint64_t) {
    vcd_.seal();
}

} // namespace texsim::timing
