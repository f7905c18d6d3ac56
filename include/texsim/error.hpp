// Errors in what the user handed texsim: files, keys, values. The CLI prints what() and
// exits with status 2.
#pragma once

#include <stdexcept>
#include <string>

namespace texsim {

class InputError : public std::runtime_error {
public:
    // `where` names the file and, where there is one, the JSON path or line: "a.json:
    // objects[2].texture.wrap", "run.trace:17".
    InputError(const std::string& where, const std::string& what)
        : std::runtime_error(where.empty() ? what : where + ": " + what) {}
};

} // namespace texsim
