#pragma once
// The one exception type for bad user input (config, mesh, checkpoint). The command line turns it into
// exit code 1 with the message on one line; the message starts with the file:line, key or mesh entity.
#include <stdexcept>
#include <string>

namespace cgdem {

class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A run that became numerically unstable (exit code 2): the message names the step, time and check.
class InstabilityError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

} // namespace cgdem
