#pragma once
// The progress line of `cgdem run`: simulated time against the end time, gas and DEM steps per second and
// the estimated time left. On a terminal it redraws one line in place (carriage return) at most a few times
// a second; into a file or pipe (batch jobs, nohup, cluster queues) it prints a plain line every
// logInterval_s of wall time (30 s by default), flushed at once, so a slow run can be told from a hung one
// without flooding the log with carriage returns. A Progress with a line sink hands the same lines to a
// log (the run's log.txt) instead of a stream.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

namespace cgdem::io {

struct ProgressOptions {
    bool quiet = false;              // --quiet: never print
    double redrawInterval_s = 0.25;  // terminal: at most ~4 redraws per second
    double logInterval_s = 30.0;     // not a terminal: one line per this many seconds; 0 prints nothing
};

class Progress {
public:
    using Clock = std::chrono::steady_clock;
    enum class Mode { Redraw, Log, Silent };

    // Picks the mode from `stream` (isatty) and the options.
    Progress(double startTime_s, double endTime_s, ProgressOptions options = {}, std::FILE* stream = stderr);
    // Explicit mode and interval, e.g. to show a redrawn line on a stream that is not a terminal.
    Progress(double startTime_s, double endTime_s, Mode mode, double interval_s, std::FILE* stream,
             Clock::time_point wallStart = Clock::now());
    // Plain lines every interval_s, handed to `sink` (without a line end) instead of printed.
    using LineSink = std::function<void(const std::string&)>;
    Progress(double startTime_s, double endTime_s, double interval_s, LineSink sink,
             Clock::time_point wallStart = Clock::now());
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;
    ~Progress();

    // Reports the state after a step: the simulated time and the total gas and DEM steps so far. Cheap when
    // nothing is due, so it can be called every step.
    void update(double simTime_s, std::int64_t gasSteps, std::int64_t demSteps) {
        update(simTime_s, gasSteps, demSteps, Clock::now());
    }
    void update(double simTime_s, std::int64_t gasSteps, std::int64_t demSteps, Clock::time_point now);

    // Erases a redrawn line so that a log message can be printed on a clean line; the next update redraws.
    void clear();
    // Prints the final state (and ends the redrawn line). Called by the destructor if not called before.
    void finish();

    Mode mode() const { return mode_; }
    // The text of the line for the current state, without \r or \n.
    std::string line() const;

private:
    void print(bool final);

    double startTime_s_;
    double endTime_s_;
    Mode mode_;
    Clock::duration interval_;
    std::FILE* stream_;
    LineSink sink_;

    Clock::time_point wallStart_;
    Clock::time_point lastPrint_;
    bool printedOnce_ = false;
    bool lineOpen_ = false;   // a redrawn line is on screen without a newline
    bool finished_ = false;
    std::size_t lastLineLength_ = 0;

    // Latest state and the rates measured since the previous print, smoothed.
    double simTime_s_ = 0.0;
    std::int64_t gasSteps_ = 0;
    std::int64_t demSteps_ = 0;
    double lastSimTime_s_ = 0.0;
    std::int64_t lastGasSteps_ = 0;
    std::int64_t lastDemSteps_ = 0;
    double gasRate_ = 0.0;      // gas steps per wall second
    double demRate_ = 0.0;      // DEM steps per wall second
    double simRate_ = 0.0;      // simulated seconds per wall second
    bool haveRates_ = false;
};

} // namespace cgdem::io
