// `texsim diff`: compares two stage traces record by record (docs/trace_format.md).
#include "texsim/error.hpp"
#include "texsim/trace.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace texsim::trace {

namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

std::string hex(std::uint64_t v, int width) {
    const int nd = (width + 3) / 4;
    std::string s(static_cast<std::size_t>(nd), '0');
    for (int i = nd - 1; i >= 0; --i, v >>= 4)
        s[static_cast<std::size_t>(i)] = "0123456789abcdef"[v & 15];
    return "0x" + s;
}

std::string shortest(double v) {
    char b[64];
    const auto r = std::to_chars(b, b + sizeof b, v);
    return std::string(b, r.ptr);
}

// "0x0f80 (= 15.5)"
std::string show(const FieldSpec& f, std::uint64_t bits) {
    return hex(bits, f.width()) + " (= " + shortest(f.value(bits)) + ")";
}

std::string pixel(const Header& h, const Record& r) {
    return "pixel (" + std::to_string(r.x) + ", " + std::to_string(r.y) + ") stage " +
           h.stages[r.stage].name;
}

struct StageStats {
    std::uint64_t compared = 0, differing = 0, only = 0; // only: records with no counterpart
    std::vector<std::uint64_t> field_diffs;              // per field of A's stage
};

// The next record whose stage has a counterpart in the other trace; skipped ones counted.
bool next_common(Reader& r, Record& rec, const std::vector<std::size_t>& map,
                 std::vector<StageStats>& stats) {
    while (r.next(rec)) {
        if (map[rec.stage] != kNone) return true;
        ++stats[rec.stage].only;
    }
    return false;
}

class Diff {
public:
    Diff(Reader& a, Reader& b, std::ostream& out, const DiffOptions& opt)
        : a_(a), b_(b), ha_(a.header()), hb_(b.header()), out_(out), opt_(opt) {}

    int run() {
        out_ << "A: " << a_.name() << "\nB: " << b_.name() << "\n";
        compare_headers();
        map_layouts();
        compare_records();
        summary();
        return differ_ ? 1 : 0;
    }

private:
    Reader &a_, &b_;
    const Header &ha_, &hb_;
    std::ostream& out_;
    const DiffOptions& opt_;
    bool differ_ = false;
    std::vector<std::string> reasons_;           // for the verdict
    std::vector<std::size_t> a2b_, b2a_;         // stage maps
    std::vector<std::vector<std::size_t>> fa2b_; // per A stage: A field -> B field or kNone
    std::vector<StageStats> sa_, sb_;
    std::uint64_t reported_ = 0, unreported_ = 0, records_differing_ = 0;

    void note(const std::string& what, const std::string& va, const std::string& vb) {
        out_ << "note: " << what << " differs: A=" << va << " B=" << vb << "\n";
    }
    void difference(const std::string& what, const std::string& reason) {
        out_ << "difference: " << what << "\n";
        differ_ = true;
        if (std::find(reasons_.begin(), reasons_.end(), reason) == reasons_.end())
            reasons_.push_back(reason);
    }

    void compare_headers() {
        if (ha_.model_version != hb_.model_version)
            note("model version", ha_.model_version, hb_.model_version);
        if (ha_.config_hash != hb_.config_hash) {
            std::ostringstream x, y;
            x << std::hex << std::setw(16) << std::setfill('0') << ha_.config_hash;
            y << std::hex << std::setw(16) << std::setfill('0') << hb_.config_hash;
            note("config hash", x.str(), y.str());
        }
        if (ha_.scene != hb_.scene) note("scene", "'" + ha_.scene + "'", "'" + hb_.scene + "'");
        const auto find = [](const Header& h, const std::string& k) -> const std::string* {
            for (const auto& [mk, mv] : h.meta)
                if (mk == k) return &mv;
            return nullptr;
        };
        for (const auto& [k, v] : ha_.meta) {
            const std::string* w = find(hb_, k);
            if (!w)
                out_ << "note: meta " << k << " only in A: '" << v << "'\n";
            else if (*w != v)
                note("meta " + k, "'" + v + "'", "'" + *w + "'");
        }
        for (const auto& [k, v] : hb_.meta)
            if (!find(ha_, k)) out_ << "note: meta " << k << " only in B: '" << v << "'\n";
        if (ha_.width != hb_.width || ha_.height != hb_.height)
            difference("frame size differs: A=" + std::to_string(ha_.width) + "x" +
                           std::to_string(ha_.height) + " B=" + std::to_string(hb_.width) + "x" +
                           std::to_string(hb_.height),
                       "frame size differs");
    }

    // Matches stages and fields by name; anything else than an identical layout is a
    // difference, but the common stages and fields are still compared.
    void map_layouts() {
        const std::string reason = "stage layout differs";
        a2b_.assign(ha_.stages.size(), kNone);
        b2a_.assign(hb_.stages.size(), kNone);
        fa2b_.resize(ha_.stages.size());
        sa_.resize(ha_.stages.size());
        sb_.resize(hb_.stages.size());
        for (std::size_t i = 0; i < ha_.stages.size(); ++i) {
            const StageSpec& s = ha_.stages[i];
            sa_[i].field_diffs.assign(s.fields.size(), 0);
            fa2b_[i].assign(s.fields.size(), kNone);
            const std::size_t j = hb_.find_stage(s.name);
            if (j == hb_.stages.size()) {
                difference("stage " + s.name + " only in A (its records are not compared)", reason);
                continue;
            }
            a2b_[i] = j;
            b2a_[j] = i;
            const StageSpec& t = hb_.stages[j];
            bool order = s.fields.size() == t.fields.size();
            for (std::size_t k = 0; k < s.fields.size(); ++k) {
                const FieldSpec& f = s.fields[k];
                std::size_t m = 0;
                while (m < t.fields.size() && t.fields[m].name != f.name) ++m;
                if (m == t.fields.size()) {
                    difference("stage " + s.name + " field " + f.name + " only in A", reason);
                    order = false;
                } else if (t.fields[m].format() != f.format()) {
                    difference("stage " + s.name + " field " + f.name + " format differs: A=" +
                                   f.format() + " B=" + t.fields[m].format() + " (not compared)",
                               reason);
                } else {
                    fa2b_[i][k] = m;
                    order = order && m == k;
                }
            }
            for (const FieldSpec& g : t.fields) {
                if (std::none_of(s.fields.begin(), s.fields.end(),
                                 [&](const FieldSpec& f) { return f.name == g.name; })) {
                    difference("stage " + s.name + " field " + g.name + " only in B", reason);
                    order = false;
                }
            }
            if (!order && s.fields.size() == t.fields.size() &&
                std::all_of(fa2b_[i].begin(), fa2b_[i].end(), [](auto m) { return m != kNone; }))
                difference("stage " + s.name + " declares its fields in another order", reason);
        }
        for (std::size_t j = 0; j < hb_.stages.size(); ++j)
            if (b2a_[j] == kNone)
                difference("stage " + hb_.stages[j].name +
                               " only in B (its records are not compared)",
                           reason);
        std::vector<std::size_t> common_a, common_b;
        for (std::size_t i = 0; i < a2b_.size(); ++i)
            if (a2b_[i] != kNone) common_a.push_back(a2b_[i]);
        for (std::size_t j = 0; j < b2a_.size(); ++j)
            if (b2a_[j] != kNone) common_b.push_back(j);
        if (common_a != common_b) difference("stages are declared in another order", reason);
    }

    void divergence(const Record& ra, const FieldSpec& f, std::uint64_t va, std::uint64_t vb) {
        if (reported_ >= opt_.max_reported) {
            ++unreported_;
            return;
        }
        ++reported_;
        out_ << pixel(ha_, ra) << " field " << f.name << ": A=" << show(f, va)
             << " B=" << show(f, vb);
        if (f.width() < 64) {
            const std::int64_t d = f.raw(vb) - f.raw(va);
            out_ << ", B-A = " << (d > 0 ? "+" : "") << d << " LSB";
        }
        out_ << " [A:" << a_.line() << " B:" << b_.line() << "]\n";
    }

    void compare_records() {
        Record ra, rb;
        std::uint64_t n = 0;
        for (;;) {
            const bool ga = next_common(a_, ra, a2b_, sa_);
            const bool gb = next_common(b_, rb, b2a_, sb_);
            if (!ga || !gb) {
                if (ga || gb) extra(ga ? a_ : b_, ga ? ra : rb, ga ? "A" : "B", ga ? "B" : "A");
                break;
            }
            ++n;
            if (ra.x != rb.x || ra.y != rb.y || a2b_[ra.stage] != rb.stage) {
                difference("traces out of step at record " + std::to_string(n) + ": A has " +
                               pixel(ha_, ra) + " [A:" + std::to_string(a_.line()) + "], B has " +
                               pixel(hb_, rb) + " [B:" + std::to_string(b_.line()) +
                               "]; comparison stopped",
                           "out of step at record " + std::to_string(n));
                while (a_.next(ra)) { // still check both traces to their trailers
                }
                while (b_.next(rb)) {
                }
                break;
            }
            StageStats& st = sa_[ra.stage];
            ++st.compared;
            bool any = false;
            const std::vector<std::size_t>& fmap = fa2b_[ra.stage];
            for (std::size_t k = 0; k < fmap.size(); ++k) {
                if (fmap[k] == kNone) continue;
                const std::uint64_t va = ra.bits[k], vb = rb.bits[fmap[k]];
                if (va == vb) continue;
                any = true;
                ++st.field_diffs[k];
                divergence(ra, ha_.stages[ra.stage].fields[k], va, vb);
            }
            if (any) {
                ++st.differing;
                ++records_differing_;
                differ_ = true;
            }
        }
        if (unreported_ > 0)
            out_ << "... " << unreported_
                 << " more divergences not listed (max_reported = " << opt_.max_reported << ")\n";
    }

    // One trace ended: count the other's remaining records (and check its trailer).
    void extra(Reader& r, Record& rec, const char* longer, const char* shorter) {
        const std::string first =
            pixel(r.header(), rec) + " [" + longer + ":" + std::to_string(r.line()) + "]";
        std::uint64_t more = 1;
        while (r.next(rec)) ++more;
        difference(std::string(longer) + " has " + std::to_string(more) +
                       " more records after the end of " + shorter + " (first: " + first + ")",
                   std::string(longer) + " has " + std::to_string(more) + " extra records");
    }

    void summary() {
        std::size_t wname = 11;
        for (const StageSpec& s : ha_.stages) {
            wname = std::max(wname, s.name.size());
            for (const FieldSpec& f : s.fields) wname = std::max(wname, f.name.size() + 2);
        }
        const int wn = static_cast<int>(wname);
        out_ << "summary:\n"
             << "  " << std::left << std::setw(wn) << "stage/field" << std::right << std::setw(14)
             << "compared" << std::setw(14) << "differing"
             << "\n";
        std::size_t stages_differing = 0;
        for (std::size_t i = 0; i < ha_.stages.size(); ++i) {
            const StageSpec& s = ha_.stages[i];
            const StageStats& st = sa_[i];
            out_ << "  " << std::left << std::setw(wn) << s.name << std::right;
            if (a2b_[i] == kNone) {
                out_ << "  (only in A: " << st.only << " records not compared)\n";
                continue;
            }
            out_ << std::setw(14) << st.compared << std::setw(14) << st.differing << "\n";
            if (st.differing) ++stages_differing;
            for (std::size_t k = 0; k < s.fields.size(); ++k) {
                out_ << "    " << std::left << std::setw(wn - 2) << s.fields[k].name << std::right;
                if (fa2b_[i][k] == kNone)
                    out_ << "  (not compared)\n";
                else
                    out_ << std::setw(14) << "" << std::setw(14) << st.field_diffs[k] << "\n";
            }
        }
        for (std::size_t j = 0; j < hb_.stages.size(); ++j)
            if (b2a_[j] == kNone)
                out_ << "  " << std::left << std::setw(wn) << hb_.stages[j].name << std::right
                     << "  (only in B: " << sb_[j].only << " records not compared)\n";
        if (!differ_) {
            out_ << "traces equal\n";
            return;
        }
        out_ << "traces differ: " << records_differing_ << " records in " << stages_differing
             << " stages";
        for (const std::string& r : reasons_) out_ << "; " << r;
        out_ << "\n";
    }
};

} // namespace

int diff_streams(std::istream& a, const std::string& name_a, std::istream& b,
                 const std::string& name_b, std::ostream& out, std::ostream& err,
                 const DiffOptions& opt) {
    try {
        Reader ra(a, name_a);
        Reader rb(b, name_b);
        return Diff(ra, rb, out, opt).run();
    } catch (const InputError& e) {
        err << "texsim diff: " << e.what() << "\n";
    } catch (const std::exception& e) {
        err << "texsim diff: internal error: " << e.what() << "\n";
    }
    return 2;
}

int diff_files(const std::string& a, const std::string& b, std::ostream& out, std::ostream& err,
               const DiffOptions& opt) {
    try {
        Reader ra(a);
        Reader rb(b);
        return Diff(ra, rb, out, opt).run();
    } catch (const InputError& e) {
        err << "texsim diff: " << e.what() << "\n";
    } catch (const std::exception& e) {
        err << "texsim diff: internal error: " << e.what() << "\n";
    }
    return 2;
}

} // namespace texsim::trace
