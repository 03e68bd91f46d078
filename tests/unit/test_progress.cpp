// The terminal progress line: redraw rate limit, silence when not a terminal, rates and ETA from a
// simulated run with a known speed (the clock is injected, so the test does not sleep).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "io/Progress.hpp"

using cgdem::io::Progress;
using cgdem::io::ProgressOptions;
using namespace std::chrono_literals;

namespace {

std::string contents(std::FILE* file) {
    std::fflush(file);
    std::rewind(file);
    std::string text;
    char buffer[4096];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0) text.append(buffer, n);
    return text;
}

// A run going at `gasPerSecond` gas steps and `demPerGas` DEM steps per gas step, advancing `dtGas` simulated
// seconds per gas step; one update per gas step for `wall` of wall time.
void simulate(Progress& progress, Progress::Clock::time_point start, std::chrono::milliseconds wall, int gasPerSecond,
              int demPerGas, double dtGas) {
    const auto step = std::chrono::duration_cast<Progress::Clock::duration>(1s) / gasPerSecond;
    std::int64_t gasSteps = 0;
    for (auto now = start + step; now <= start + wall; now += step) {
        ++gasSteps;
        progress.update(static_cast<double>(gasSteps) * dtGas, gasSteps, gasSteps * demPerGas, now);
    }
}

} // namespace

// Not a terminal: a batch job's stdout gets plain lines every 30 s by default; --quiet or an interval of 0
// silences them.
TEST(Progress, PlainLinesEveryThirtySecondsWhenNotATerminalUnlessQuiet) {
    std::FILE* file = std::tmpfile();
    ASSERT_NE(file, nullptr);
    {
        Progress quiet(0.0, 1.0, ProgressOptions{.quiet = true, .logInterval_s = 5.0}, file);
        EXPECT_EQ(quiet.mode(), Progress::Mode::Silent);
        Progress none(0.0, 1.0, ProgressOptions{.logInterval_s = 0.0}, file);
        EXPECT_EQ(none.mode(), Progress::Mode::Silent);
        simulate(quiet, Progress::Clock::now(), 2000ms, 100, 10, 1e-3);
        simulate(none, Progress::Clock::now(), 2000ms, 100, 10, 1e-3);
    }
    EXPECT_EQ(contents(file), "");
    EXPECT_DOUBLE_EQ(ProgressOptions{}.logInterval_s, 30.0);
    const auto start = Progress::Clock::time_point{} + 1000s;
    {
        Progress byDefault(0.0, 100.0, ProgressOptions{}, file);
        EXPECT_EQ(byDefault.mode(), Progress::Mode::Log);
    }
    std::fclose(file);
    // 100 s of wall time at the default interval: the first update, one line per 30 s, the final line.
    file = std::tmpfile();
    ASSERT_NE(file, nullptr);
    {
        Progress progress(0.0, 100.0, Progress::Mode::Log, ProgressOptions{}.logInterval_s, file, start);
        simulate(progress, start, 100000ms, 10, 10, 1e-2);
    }
    const std::string log = contents(file);
    EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1 + 3 + 1) << log;
    std::fclose(file);
}

// log.txt: the same lines handed to a sink at the interval, flushed by the sink's owner.
TEST(Progress, LineSinkGetsPlainLinesAtTheInterval) {
    const auto start = Progress::Clock::time_point{} + 1000s;
    std::vector<std::string> lines;
    {
        Progress progress(0.0, 20.0, 2.0, [&](const std::string& line) { lines.push_back(line); }, start);
        EXPECT_EQ(progress.mode(), Progress::Mode::Log);
        simulate(progress, start, 10000ms, 100, 10, 1e-3);
    }
    ASSERT_GE(lines.size(), 1u + 4u + 1u);
    EXPECT_LE(lines.size(), 1u + 5u + 1u);
    for (const auto& line : lines) {
        EXPECT_EQ(line.find_first_of("\r\n"), std::string::npos) << line;
        EXPECT_EQ(line.rfind("t ", 0), 0u) << line;
    }
    EXPECT_NE(lines.back().find("gas 100 steps/s"), std::string::npos) << lines.back();
    Progress off(0.0, 20.0, 0.0, [&](const std::string& line) { lines.push_back(line); }, start);
    EXPECT_EQ(off.mode(), Progress::Mode::Silent);
}

TEST(Progress, RedrawsInPlaceAtMostFourTimesASecondWithRatesAndEta) {
    std::FILE* file = std::tmpfile();
    ASSERT_NE(file, nullptr);
    const auto start = Progress::Clock::time_point{} + 1000s;
    const double end_s = 20.0, dtGas = 1e-3;
    const int gasPerSecond = 100, demPerGas = 10;
    Progress progress(0.0, end_s, Progress::Mode::Redraw, 0.25, file, start);
    simulate(progress, start, 2000ms, gasPerSecond, demPerGas, dtGas);

    const std::string drawn = contents(file);
    const auto redraws = std::count(drawn.begin(), drawn.end(), '\r');
    // 2 s at <= 4 redraws per second, plus the first one, which is drawn at once.
    EXPECT_LE(redraws, 1 + 2 * 4);
    EXPECT_GE(redraws, 2 * 4 - 1);
    EXPECT_EQ(drawn.find('\n'), std::string::npos) << "a redrawn line must not scroll";

    // 2 s wall at 0.1 simulated s per wall s leaves 19.8 s to simulate: 198 s.
    const std::string line = progress.line();
    EXPECT_NE(line.find("gas 100 steps/s"), std::string::npos) << line;
    EXPECT_NE(line.find("DEM 1000 steps/s"), std::string::npos) << line;
    EXPECT_NE(line.find("ETA 3m18s"), std::string::npos) << line;
    EXPECT_NE(line.find("t 0.2 / 20 s (1.0%)"), std::string::npos) << line;

    progress.clear();
    const std::string cleared = contents(file);
    // The clear is "\r", blanks over the whole last drawn text, "\r".
    ASSERT_GT(cleared.size(), drawn.size());
    const std::string clearing(cleared.begin() + static_cast<long>(drawn.size()), cleared.end());
    const std::string lastDrawn(drawn.begin() + static_cast<long>(drawn.rfind('\r')) + 1, drawn.end());
    const std::size_t lastText = lastDrawn.find_last_not_of(' ') + 1;
    ASSERT_GE(clearing.size(), 2u);
    EXPECT_EQ(clearing.front(), '\r');
    EXPECT_EQ(clearing.back(), '\r');
    EXPECT_EQ(clearing.find_first_not_of(' ', 1), clearing.size() - 1) << "only blanks between the carriage returns";
    EXPECT_GE(clearing.size() - 2, lastText);

    progress.finish();
    const std::string finished = contents(file);
    EXPECT_EQ(finished.back(), '\n');
    EXPECT_EQ(std::count(finished.begin(), finished.end(), '\n'), 1);
    std::fclose(file);
}

TEST(Progress, LogModePrintsPlainLinesAtTheInterval) {
    std::FILE* file = std::tmpfile();
    ASSERT_NE(file, nullptr);
    const auto start = Progress::Clock::time_point{} + 1000s;
    {
        Progress progress(0.0, 20.0, Progress::Mode::Log, 2.0, file, start);
        simulate(progress, start, 10000ms, 100, 10, 1e-3);
    }   // the destructor prints the final line
    const std::string log = contents(file);
    EXPECT_EQ(log.find('\r'), std::string::npos);
    const auto lines = std::count(log.begin(), log.end(), '\n');
    // First update, then every 2 s over 10 s, then the final line.
    EXPECT_GE(lines, 1 + 4 + 1);
    EXPECT_LE(lines, 1 + 5 + 1);
    std::fclose(file);
}
