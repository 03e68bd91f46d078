#include "io/Progress.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <unistd.h>

namespace cgdem::io {

namespace {

// Rates are averaged over roughly this much wall time: long enough that a 4 Hz display of a run doing a
// few gas steps per second does not flicker, short enough to follow a slowdown (a bed starting to bubble).
constexpr double kRateTimeConstant_s = 3.0;

Progress::Mode chooseMode(const ProgressOptions& options, std::FILE* stream) {
    if (options.quiet) return Progress::Mode::Silent;
    if (::isatty(::fileno(stream))) return Progress::Mode::Redraw;
    return options.logInterval_s > 0.0 ? Progress::Mode::Log : Progress::Mode::Silent;
}

double chooseInterval(const ProgressOptions& options, std::FILE* stream) {
    return chooseMode(options, stream) == Progress::Mode::Redraw ? options.redrawInterval_s : options.logInterval_s;
}

std::string formatDuration(double seconds) {
    if (!std::isfinite(seconds)) return "?";
    const auto total = static_cast<long long>(std::llround(std::max(seconds, 0.0)));
    if (total < 60) return fmt::format("{}s", total);
    if (total < 3600) return fmt::format("{}m{:02}s", total / 60, total % 60);
    return fmt::format("{}h{:02}m", total / 3600, (total % 3600) / 60);
}

std::string formatRate(double perSecond) {
    if (perSecond >= 1e6) return fmt::format("{:.2f}M", perSecond / 1e6);
    if (perSecond >= 1e4) return fmt::format("{:.1f}k", perSecond / 1e3);
    if (perSecond >= 100) return fmt::format("{:.0f}", perSecond);
    return fmt::format("{:.3g}", perSecond);
}

} // namespace

Progress::Progress(double startTime_s, double endTime_s, ProgressOptions options, std::FILE* stream)
    : Progress(startTime_s, endTime_s, chooseMode(options, stream), chooseInterval(options, stream), stream) {}

Progress::Progress(double startTime_s, double endTime_s, Mode mode, double interval_s, std::FILE* stream,
                   Clock::time_point wallStart)
    : startTime_s_(startTime_s),
      endTime_s_(endTime_s),
      mode_(mode),
      interval_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::max(interval_s, 0.0)))),
      stream_(stream),
      wallStart_(wallStart),
      lastPrint_(wallStart),
      simTime_s_(startTime_s),
      lastSimTime_s_(startTime_s) {}

Progress::Progress(double startTime_s, double endTime_s, double interval_s, LineSink sink, Clock::time_point wallStart)
    : Progress(startTime_s, endTime_s, sink ? Mode::Log : Mode::Silent, interval_s, nullptr, wallStart) {
    sink_ = std::move(sink);
    if (interval_s <= 0.0) mode_ = Mode::Silent;
}

Progress::~Progress() {
    // A destructor must not throw; printing a line end is all that is at stake.
    if (!finished_) finish();
}

void Progress::update(double simTime_s, std::int64_t gasSteps, std::int64_t demSteps, Clock::time_point now) {
    simTime_s_ = simTime_s;
    gasSteps_ = gasSteps;
    demSteps_ = demSteps;
    if (mode_ == Mode::Silent || finished_) return;
    const Clock::duration sinceLast = now - lastPrint_;
    if (printedOnce_ && sinceLast < interval_) return;

    const double wall_s = std::chrono::duration<double>(sinceLast).count();
    if (wall_s > 0.0) {
        const double gasRate = static_cast<double>(gasSteps_ - lastGasSteps_) / wall_s;
        const double demRate = static_cast<double>(demSteps_ - lastDemSteps_) / wall_s;
        const double simRate = (simTime_s_ - lastSimTime_s_) / wall_s;
        // Exponential moving average in wall time, exact for irregular print intervals.
        const double weight = haveRates_ ? 1.0 - std::exp(-wall_s / kRateTimeConstant_s) : 1.0;
        gasRate_ += weight * (gasRate - gasRate_);
        demRate_ += weight * (demRate - demRate_);
        simRate_ += weight * (simRate - simRate_);
        haveRates_ = true;
    }
    lastPrint_ = now;
    lastGasSteps_ = gasSteps_;
    lastDemSteps_ = demSteps_;
    lastSimTime_s_ = simTime_s_;
    printedOnce_ = true;
    print(false);
}

std::string Progress::line() const {
    const double span = endTime_s_ - startTime_s_;
    const double fraction = span > 0.0 ? std::clamp((simTime_s_ - startTime_s_) / span, 0.0, 1.0) : 1.0;
    const double remaining_s = simRate_ > 0.0 ? (endTime_s_ - simTime_s_) / simRate_ : INFINITY;
    std::string text = fmt::format("t {:.4g} / {:.4g} s ({:.1f}%)", simTime_s_, endTime_s_, 100.0 * fraction);
    if (haveRates_) {
        text += fmt::format("  gas {} steps/s  DEM {} steps/s  ETA {}", formatRate(gasRate_), formatRate(demRate_),
                            formatDuration(remaining_s));
    }
    return text;
}

void Progress::print(bool final) {
    const std::string text = line();
    if (mode_ == Mode::Redraw) {
        // Pad over the tail of a longer previous line instead of relying on terminal escape codes.
        const std::size_t padding = lastLineLength_ > text.size() ? lastLineLength_ - text.size() : 0;
        std::fprintf(stream_, "\r%s%*s%s", text.c_str(), static_cast<int>(padding), "", final ? "\n" : "");
        lineOpen_ = !final;
        lastLineLength_ = text.size();
    } else if (sink_) {
        sink_(text);
        return;
    } else {
        std::fprintf(stream_, "%s\n", text.c_str());
    }
    std::fflush(stream_);
}

void Progress::clear() {
    if (mode_ != Mode::Redraw || !lineOpen_) return;
    std::fprintf(stream_, "\r%*s\r", static_cast<int>(lastLineLength_), "");
    std::fflush(stream_);
    lineOpen_ = false;
    lastLineLength_ = 0;
    printedOnce_ = false;   // redraw at the next update
}

void Progress::finish() {
    if (finished_) return;
    finished_ = true;
    if (mode_ == Mode::Silent) return;
    if (printedOnce_ || mode_ == Mode::Redraw) print(true);
}

} // namespace cgdem::io
