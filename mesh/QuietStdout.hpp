#pragma once
// Silences the process's stdout file descriptor for a scope. gmsh 4.8 (3-D recombination) and METIS
// (k-way refinement warnings) print straight to stdout, past their own verbosity options, which would
// corrupt machine-readable output such as `cgdem mesh --json`.
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>

namespace cgdem::mesh {

class QuietStdout {
public:
    QuietStdout() {
        std::fflush(stdout);
        saved_ = ::dup(STDOUT_FILENO);
        devNull_ = ::open("/dev/null", O_WRONLY);
        if (saved_ >= 0 && devNull_ >= 0) ::dup2(devNull_, STDOUT_FILENO);
    }
    ~QuietStdout() {
        std::fflush(stdout);
        if (saved_ >= 0) { ::dup2(saved_, STDOUT_FILENO); ::close(saved_); }
        if (devNull_ >= 0) ::close(devNull_);
    }
    QuietStdout(const QuietStdout&) = delete;
    QuietStdout& operator=(const QuietStdout&) = delete;

private:
    int saved_ = -1;
    int devNull_ = -1;
};

} // namespace cgdem::mesh
