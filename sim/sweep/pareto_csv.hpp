// `texsim pareto CSV --axis COLUMN…` (docs/accuracy.md "Area"): the Pareto front of a CSV's rows
// on any number of its columns, for fronts the sweep itself cannot draw because one axis is
// measured outside it (the area study's Yosys cells, scripts/area_study.sh).
#pragma once

#include <string>
#include <vector>

namespace texsim::sweep {

// `csv` (the text of file `path`: a header row, then rows of as many comma-separated cells) with
// a column `name` appended: 1 on the rows on the front of the columns `axes` (pareto_front_axes,
// lower is better on each), 0 on the others. An empty cell (a stage no pixel reached) keeps its
// row off the front; "inf" is infinity. InputError naming `path` (and the line and the column)
// for no axes, a missing or repeated column, a name already in the header, a row of another
// width, or a cell that is not a number.
std::string mark_pareto_csv(const std::string& csv, const std::string& path,
                            const std::vector<std::string>& axes, const std::string& name);

} // namespace texsim::sweep
