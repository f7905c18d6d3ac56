// `texsim pareto CSV --axis COLUMN…`: a CSV's rows with their Pareto front marked, on stdout
// (sim/sweep/pareto_csv.hpp, docs/accuracy.md "Area").
#include <fstream>
#include <ostream>
#include <sstream>

#include "cli/commands.hpp"
#include "sweep/pareto_csv.hpp"
#include "texsim/error.hpp"

namespace texsim::cli {

namespace {

struct ParetoOptions {
    std::string csv;
    std::vector<std::string> axes;
    std::string column = "front";
};

} // namespace

void add_pareto_command(CLI::App& app, std::vector<Command>& commands) {
    auto* sub = app.add_subcommand(
        "pareto", "Print a CSV (e.g. a sweep.csv with more columns) with a column appended that "
                  "is 1 on the rows of the Pareto front of the given columns, lower being better "
                  "on each (docs/accuracy.md \"Area\")");
    auto o = std::make_shared<ParetoOptions>();
    sub->add_option("CSV", o->csv, "CSV file: a header row, then rows")->required();
    sub->add_option("--axis", o->axes,
                    "A column of the front (lower is better); repeatable, at least one")
        ->required();
    sub->add_option("--column", o->column, "Name of the appended column")->capture_default_str();
    commands.push_back({sub, [o](std::ostream& out, std::ostream&) {
                            std::ifstream in(o->csv, std::ios::binary);
                            if (!in) throw InputError(o->csv, "cannot read the file");
                            std::ostringstream text;
                            text << in.rdbuf();
                            out << sweep::mark_pareto_csv(text.str(), o->csv, o->axes, o->column);
                            return 0;
                        }});
}

} // namespace texsim::cli
