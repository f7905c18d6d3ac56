// The range of every numeric command-line option, in one place (docs/outputs.md, "Numeric
// options", lists the same table). A value outside its range, NaN or an infinity is refused
// by the parser: exit 2 naming the option and the value, before any work.
#pragma once

#include <cmath>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

namespace texsim::cli {

struct NumericRange {
    double min, max;
};

// render / trace / verify --threads, bench --threads (threads; default: the hardware's
// concurrency).
inline constexpr NumericRange kThreads{1, 256};
// timing-study --divide, sweep --divide (resolution divisor; default 1).
inline constexpr NumericRange kDivide{1, 64};
// sweep --jobs (points at once; default 1).
inline constexpr NumericRange kJobs{1, 256};
// bench --seconds (seconds; default 10), bench --rounds (default 5).
inline constexpr NumericRange kBenchSeconds{0.1, 3600};
inline constexpr NumericRange kBenchRounds{1, 100};
// diff --max (divergences named; default 10).
inline constexpr NumericRange kDiffMax{0, 1000000};
// regress --attempt (a task's attempt number, set by the collector; default 1).
inline constexpr NumericRange kRegressAttempt{1, 11};
// sweep --retries (Slurm rounds after the first; default 2), sweep --point (a task's point,
// set by the collector; 0 … the sweep cap − 1).
inline constexpr NumericRange kSweepRetries{0, 10};
inline constexpr NumericRange kSweepPoint{0, 99999};

// A CLI11 check: the value is a finite number within `r` (CLI::Range lets NaN through).
inline CLI::Validator within(NumericRange r) {
    const auto text = [](double v) {
        std::ostringstream o;
        o << v;
        return o.str();
    };
    const std::string range = "[" + text(r.min) + ", " + text(r.max) + "]";
    return CLI::Validator(
        [r, range](std::string& value) -> std::string {
            double v = 0;
            if (!CLI::detail::lexical_cast(value, v)) return "'" + value + "' is not a number";
            if (!std::isfinite(v) || v < r.min || v > r.max)
                return "value '" + value + "' not in range " + range;
            return {};
        },
        range);
}

} // namespace texsim::cli
