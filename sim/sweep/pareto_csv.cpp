#include "sweep/pareto_csv.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "sweep/sweep_math.hpp"
#include "texsim/error.hpp"

namespace texsim::sweep {

namespace {

std::vector<std::string> split_cells(const std::string& line) {
    std::vector<std::string> cells(1);
    for (char c : line) {
        if (c == ',')
            cells.emplace_back();
        else
            cells.back() += c;
    }
    return cells;
}

// A cell as a number: empty → NaN (off the front), "inf" → infinity; anything else must be a
// whole decimal number.
double cell_value(const std::string& cell, const std::string& where) {
    if (cell.empty()) return std::numeric_limits<double>::quiet_NaN();
    if (cell == "inf") return std::numeric_limits<double>::infinity();
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(cell.c_str(), &end);
    if (end != cell.c_str() + cell.size() || errno == ERANGE || cell == "nan" || cell == "-nan")
        throw InputError(where, "'" + cell + "' is not a number");
    return v;
}

} // namespace

std::string mark_pareto_csv(const std::string& csv, const std::string& path,
                            const std::vector<std::string>& axes, const std::string& name) {
    if (axes.empty()) throw InputError(path, "no --axis given");
    std::istringstream in(csv);
    std::string line;
    if (!std::getline(in, line)) throw InputError(path, "empty file (no header row)");
    const std::vector<std::string> header = split_cells(line);
    if (std::find(header.begin(), header.end(), name) != header.end())
        throw InputError(path, "the header already has a column '" + name + "'");
    std::vector<std::size_t> at;
    for (const std::string& axis : axes) {
        const auto it = std::find(header.begin(), header.end(), axis);
        if (it == header.end()) throw InputError(path, "no column '" + axis + "' in the header");
        const std::size_t k = std::size_t(it - header.begin());
        if (std::find(at.begin(), at.end(), k) != at.end())
            throw InputError(path, "--axis '" + axis + "' given twice");
        at.push_back(k);
    }
    std::vector<std::string> rows;
    std::vector<std::vector<double>> points;
    for (std::size_t number = 2; std::getline(in, line); ++number) {
        const std::string where = path + ":" + std::to_string(number);
        const std::vector<std::string> cells = split_cells(line);
        if (cells.size() != header.size())
            throw InputError(where, std::to_string(cells.size()) + " cells, the header has " +
                                        std::to_string(header.size()));
        std::vector<double> point;
        for (std::size_t k = 0; k < at.size(); ++k)
            point.push_back(cell_value(cells[at[k]], where + ": column " + axes[k]));
        points.push_back(std::move(point));
        rows.push_back(line);
    }
    std::vector<bool> on(rows.size(), false);
    for (std::size_t i : pareto_front_axes(points)) on[i] = true;
    std::string out = csv.substr(0, csv.find('\n')) + "," + name + "\n";
    for (std::size_t i = 0; i < rows.size(); ++i) out += rows[i] + (on[i] ? ",1\n" : ",0\n");
    return out;
}

} // namespace texsim::sweep
