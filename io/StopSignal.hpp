#pragma once
// SIGINT / SIGTERM during a run: the handler only records the signal (async-signal-safe); the time loop
// checks it after each coupling step, writes a checkpoint and the summary, and the command exits with
// 128 + the signal number (130 for SIGINT, 143 for SIGTERM, the shell's convention for "ended by a signal")
// — after a clean shutdown, so a script can tell an interrupted run from a finished (0) or failed one.
// A second signal while the first is being handled restores the default action: Ctrl-C twice still kills.
namespace cgdem::io {

class StopSignal {
public:
    // Installs the handlers; the destructor restores the previous ones. One instance at a time.
    StopSignal();
    ~StopSignal();
    StopSignal(const StopSignal&) = delete;
    StopSignal& operator=(const StopSignal&) = delete;

    // The signal received since construction, or 0.
    int received() const;
};

} // namespace cgdem::io
