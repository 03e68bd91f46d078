#pragma once
// `cgdem run`: one case from config to output folder — resolved config, log, VTK series in case.pvd,
// probes.csv, checkpoints, summary.json with the probe statistics and the task-time profile, progress.
//
// Per coupling step, after the step: VTK snapshot when the step crossed a multiple of [output] vtk_interval
// (and at the end); a probes.csv row (and a statistics sample) when it crossed a multiple of probe_interval
// (every step for 0); a checkpoint when it crossed a multiple of checkpoint_interval, alternating between
// checkpoint_a.bin and checkpoint_b.bin. The run's end also writes a checkpoint (so a finished run can be
// extended with --restart and a later --end). On SIGINT/SIGTERM the current step is finished, a checkpoint
// and summary.json are written, and RunResult::stopSignal says which signal ended the run.
//
// With `restartFrom`, the state is restored from that checkpoint (refused if it is from another mesh or an
// incompatible config, io/Checkpoint.hpp); case.pvd and probes.csv in the output folder are cut back to
// the checkpoint time and continued, and the continuation is bitwise identical to an uninterrupted run.
#include <filesystem>
#include <optional>
#include <string>

#include "engine/graph/Effect.hpp"

namespace cgdem::io {

struct RunOptions {
    int threads = 0;                          // 0 = all hardware threads
    std::optional<double> endTime;            // --end overrides [time] end
    std::filesystem::path outDir;             // empty = out/<case name>
    bool quiet = false;
    double progressInterval_s = 30.0;         // plain progress lines (batch stdout, log.txt) every this many wall s; 0: none
    std::filesystem::path restartFrom;       // --restart FILE; empty = start at t = 0
    // The effects to build the scene from; null = the effects linked into this program (tests pass their own).
    const graph::EffectRegistry* registry = nullptr;
};

struct RunResult {
    std::filesystem::path outDir;
    double wallSeconds = 0.0;
    long steps = 0;
    long restartStep = -1;        // the step the run restarted from, -1 without --restart
    int stopSignal = 0;           // SIGINT / SIGTERM that ended the run early, 0 if it ran to the end
    std::filesystem::path lastCheckpoint;
};

// Throws InputError (bad case), InstabilityError (the run became unstable), OutputError (cannot write).
RunResult runCase(const CaseParams& params, const RunOptions& options);

// The output folder a run would use.
std::filesystem::path outputFolder(const CaseParams& params, const RunOptions& options);

} // namespace cgdem::io
