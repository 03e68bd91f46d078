#pragma once
// Runs the case in `folder` (its case.toml) quietly on two threads into `out` up to `end`, from the checkpoint
// `restart` if given: the run the restart tests compare against a split one.
#include <filesystem>

#include "io/CaseRun.hpp"
#include "io/Config.hpp"

namespace cgdem::test {

inline io::RunResult runFolder(const std::filesystem::path& folder, const std::filesystem::path& out, double end,
                               const std::filesystem::path& restart = {}) {
    io::RunOptions options;
    options.quiet = true;
    options.threads = 2;
    options.outDir = out;
    options.endTime = end;
    options.restartFrom = restart;
    return io::runCase(io::loadConfig(folder), options);
}

} // namespace cgdem::test
