// The verifier's report: a readable table per profile, and the same numbers as JSON.
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "verify/verifier.hpp"

namespace texsim::verify {

namespace {

std::string num(double x, int precision = 4) {
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    std::ostringstream o;
    o << std::fixed << std::setprecision(precision) << x;
    return o.str();
}

// JSON has no NaN or infinity: null.
std::string jnum(double x) {
    if (!std::isfinite(x)) return "null";
    std::ostringstream o;
    o << std::setprecision(17) << x;
    return o.str();
}

} // namespace

void print_report(std::ostream& out, const Report& r) {
    out << "profile " << r.profile << ": " << r.conforming << " of " << r.checked
        << " checked pixels conform (" << num(100.0 * r.fraction_conforming(), 3) << " %)"
        << (r.conforms() ? "" : "  ** OUTSIDE THE RULES **") << "\n";
    out << "  pixels " << r.pixels << ": background " << r.background << ", untextured "
        << r.untextured << ", free-form (not checked) " << r.free_form
        << ", chained (texture not checked) " << r.chained << ", contour (final "
        << "colour not checked) " << r.contour << "; lookups skipped: out of the s16.8 range "
        << r.out_of_range << ", no exact hit " << r.no_exact << " (pixels left unchecked "
        << r.unchecked << ")\n";
    out << "  " << std::left << std::setw(12) << "stage" << std::right << std::setw(9) << "checked"
        << std::setw(9) << "outside"
        << "  worst pixel (x, y) value [allowed] margin\n";
    for (std::size_t s = 0; s < kStages; ++s) {
        const StageResult& st = r.stages[s];
        out << "  " << std::left << std::setw(12) << stage_name(Stage(s)) << std::right
            << std::setw(9) << st.checked << std::setw(9) << st.outside << "  ";
        if (st.worst) {
            const Worst& w = *st.worst;
            out << "(" << w.x << ", " << w.y << ") " << w.what << " " << num(w.value) << " ["
                << num(w.allowed.lo) << ", " << num(w.allowed.hi) << "] " << num(w.margin) << " "
                << stage_unit(Stage(s));
        } else {
            out << "-";
        }
        out << "\n";
    }
    const LambdaOffset& o = r.lambda_offset;
    out << "  lambda - log2(rho_max) (bias and footprint level taken out, " << o.count
        << " unclamped pixels): mean " << num(o.mean()) << ", min " << num(o.min) << ", max "
        << num(o.max) << " levels\n";
}

void print_json(std::ostream& out, const std::vector<Report>& reports, const std::string& scene) {
    out << "{\n  \"scene\": \"";
    for (char ch : scene) {
        if (ch == '"' || ch == '\\') out << '\\';
        if (static_cast<unsigned char>(ch) < 0x20) {
            out << "\\u" << std::hex << std::setw(4) << std::setfill('0') << int(ch) << std::dec
                << std::setfill(' ');
            continue;
        }
        out << ch;
    }
    out << "\",\n  \"profiles\": [";
    for (std::size_t k = 0; k < reports.size(); ++k) {
        const Report& r = reports[k];
        out << (k ? "," : "") << "\n    {\n      \"profile\": \"" << r.profile << "\",\n"
            << "      \"pixels\": " << r.pixels << ", \"checked\": " << r.checked
            << ", \"conforming\": " << r.conforming
            << ", \"fraction_conforming\": " << jnum(r.fraction_conforming()) << ",\n"
            << "      \"background\": " << r.background << ", \"untextured\": " << r.untextured
            << ", \"free_form\": " << r.free_form << ", \"chained\": " << r.chained
            << ", \"contour\": " << r.contour << ", \"out_of_range\": " << r.out_of_range
            << ", \"no_exact\": " << r.no_exact << ", \"unchecked\": " << r.unchecked
            << ",\n      \"lambda_offset\": {\"count\": " << r.lambda_offset.count
            << ", \"mean\": " << jnum(r.lambda_offset.mean())
            << ", \"min\": " << jnum(r.lambda_offset.min)
            << ", \"max\": " << jnum(r.lambda_offset.max) << "},\n      \"stages\": [";
        for (std::size_t s = 0; s < kStages; ++s) {
            const StageResult& st = r.stages[s];
            out << (s ? "," : "") << "\n        {\"stage\": \"" << stage_name(Stage(s))
                << "\", \"unit\": \"" << stage_unit(Stage(s)) << "\", \"checked\": " << st.checked
                << ", \"outside\": " << st.outside << ", \"worst\": ";
            if (st.worst) {
                const Worst& w = *st.worst;
                out << "{\"x\": " << w.x << ", \"y\": " << w.y << ", \"what\": \"" << w.what
                    << "\", \"value\": " << jnum(w.value) << ", \"lo\": " << jnum(w.allowed.lo)
                    << ", \"hi\": " << jnum(w.allowed.hi) << ", \"margin\": " << jnum(w.margin)
                    << "}}";
            } else {
                out << "null}";
            }
        }
        out << "\n      ]\n    }";
    }
    out << "\n  ]\n}\n";
}

} // namespace texsim::verify
