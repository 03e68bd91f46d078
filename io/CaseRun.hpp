#pragma once
// `cgdem run`: one case from config to output folder — resolved config, log, VTK series in case.pvd,
// summary.json with the task-time profile, progress on the terminal.
#include <filesystem>
#include <optional>
#include <string>

#include "engine/graph/CaseParams.hpp"

namespace cgdem::io {

struct RunOptions {
    int threads = 0;                          // 0 = all hardware threads
    std::optional<double> endTime;            // --end overrides [time] end
    std::filesystem::path outDir;             // empty = out/<case name>
    bool quiet = false;
};

struct RunResult {
    std::filesystem::path outDir;
    double wallSeconds = 0.0;
    long steps = 0;
};

// Throws InputError (bad case), InstabilityError (the run became unstable), OutputError (cannot write).
RunResult runCase(const CaseParams& params, const RunOptions& options);

// The output folder a run would use.
std::filesystem::path outputFolder(const CaseParams& params, const RunOptions& options);

} // namespace cgdem::io
