// Checkpoints: CRC-32 is the standard one; N steps + restart + N steps is bitwise the 2N-step run (and the
// test sees that the second part did only N steps); truncated, corrupted and foreign checkpoints (another
// mesh, another config) are refused with a message naming what differs; SIGINT stops a run cleanly with
// a loadable checkpoint.
#include "TestFolder.hpp"
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <thread>

#include "RunTestEffect.hpp"
#include "engine/graph/Simulation.hpp"
#include "io/CaseMesh.hpp"
#include "io/CaseRun.hpp"
#include "io/Checkpoint.hpp"
#include "io/Config.hpp"
#include "io/Crc32.hpp"
#include "io/SummaryJson.hpp"
#include "mesh/InputError.hpp"

#include <fmt/format.h>
#include "CgdemProcess.hpp"

extern char** environ;

using namespace cgdem;
namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace {
using cgdem::test::readWholeFile;

const char* kOutput = "[output]\nvtk_interval = 0.005\ncheckpoint_interval = 0.004\nstatistics_from = 0.002\n\n"
                      "[[output.probe]]\nname = \"low\"\npoint = [0.01, 0.04, 0.03]\n\n"
                      "[[output.probe]]\nname = \"high\"\npoint = [0.03, 0.01, 0.17]\n\n"
                      "[[output.pressure_drop]]\nname = \"bed\"\nfrom = \"low\"\nto = \"high\"\n";

io::RunResult run(const fs::path& caseFolder, const fs::path& out, double end, const fs::path& restart = {}) {
    static const auto registry = runtest::testRegistry();
    io::RunOptions options;
    options.quiet = true;
    options.outDir = out;
    options.endTime = end;
    options.registry = &registry;
    options.restartFrom = restart;
    return io::runCase(io::loadConfig(caseFolder), options);
}

// Restores `file` into a fresh state of the case at `caseFolder` (with its overrides).
io::CheckpointInfo load(const fs::path& caseFolder, const fs::path& file, const std::vector<std::string>& overrides = {}) {
    static const auto registry = runtest::testRegistry();
    const CaseParams params = io::loadConfig(caseFolder, overrides);
    graph::Simulation simulation(params, io::loadCaseMesh(params), registry);
    // The run loop's own sections, as runCase registers them.
    simulation.state().checkpointSections.push_back({"io.output", [](std::ostream&) {}, [](std::istream& in) { in.ignore(4); }});
    simulation.state().checkpointSections.push_back({"io.statistics", [](std::ostream&) {}, [](std::istream& in) {
        in.ignore(std::numeric_limits<std::streamsize>::max()); in.clear(); }});
    return io::readCheckpoint(file, simulation.state(), io::physicsFingerprint(params));
}

} // namespace

TEST(Crc32, StandardCheckValue) {
    EXPECT_EQ(io::Crc32::of("123456789"), 0xCBF43926u);
    EXPECT_EQ(io::Crc32::of(""), 0u);
}

TEST(Checkpoint, RestartContinuesBitwiseIdentically) {
    const fs::path folder = runtest::writeTestCase(cgdem::test::testFolder() / "restart", kOutput);
    const fs::path whole = folder / "whole", split = folder / "split";
    fs::remove_all(whole);
    fs::remove_all(split);
    const io::RunResult a = run(folder, whole, 0.02);
    const io::RunResult first = run(folder, split, 0.01);
    EXPECT_EQ(first.steps, 10);
    ASSERT_FALSE(first.lastCheckpoint.empty());
    const io::RunResult second = run(folder, split, 0.02, first.lastCheckpoint);
    EXPECT_EQ(second.restartStep, 10);
    EXPECT_EQ(second.steps, 20);
    EXPECT_EQ(a.steps, 20);

    // The restart happened: the second process computed only the last 10 steps.
    const auto sWhole = io::SummaryJson::read(whole / "summary.json"), sSplit = io::SummaryJson::read(split / "summary.json");
    EXPECT_EQ(sWhole.at("test.steps_in_process").get<double>(), 20.0);
    EXPECT_EQ(sSplit.at("test.steps_in_process").get<double>(), 10.0);
    EXPECT_EQ(sSplit.at("restart.from_step").get<long>(), 10);

    // Every output byte for byte: snapshots, series, probes; statistics bit for bit.
    for (const char* file : {"case.pvd", "probes.csv", "gas_000004.vtu", "parcels_000004.vtp", "gas_000002.vtu"})
        EXPECT_EQ(readWholeFile(whole / file), readWholeFile(split / file)) << file;
    EXPECT_FALSE(readWholeFile(whole / "gas_000004.vtu").empty());
    for (const char* key : {"bed", "pressure", "voidage_profile", "health", "statistics"})
        EXPECT_EQ(sWhole.document().at(key), sSplit.document().at(key)) << key;
    // And the state itself: the final checkpoints hold the same sections (the time-loop step included).
    EXPECT_EQ(readWholeFile(a.lastCheckpoint), readWholeFile(second.lastCheckpoint));
}

TEST(Checkpoint, AlternatesBetweenTwoFiles) {
    const fs::path folder = runtest::writeTestCase(cgdem::test::testFolder() / "alternate", kOutput);
    fs::remove_all(folder / "out");
    run(folder, folder / "out", 0.01);
    // Checkpoints at 4 and 8 ms and at the end: a, b, a.
    EXPECT_TRUE(fs::exists(folder / "out" / "checkpoint_a.bin"));
    EXPECT_TRUE(fs::exists(folder / "out" / "checkpoint_b.bin"));
    EXPECT_EQ(load(folder, folder / "out" / "checkpoint_b.bin").step, 8);
    EXPECT_EQ(load(folder, folder / "out" / "checkpoint_a.bin").step, 10);
}

TEST(Checkpoint, TruncatedCorruptedAndForeignFilesAreRefused) {
    const fs::path folder = runtest::writeTestCase(cgdem::test::testFolder() / "refuse", kOutput);
    fs::remove_all(folder / "out");
    const io::RunResult result = run(folder, folder / "out", 0.005);
    const std::string good = readWholeFile(result.lastCheckpoint);
    ASSERT_GT(good.size(), 100u);
    EXPECT_EQ(load(folder, result.lastCheckpoint).step, 5);
    auto refused = [&](const std::string& bytes, const std::string& expected, const std::vector<std::string>& overrides = {}) {
        const fs::path bad = folder / "bad.bin";
        std::ofstream(bad, std::ios::binary) << bytes;
        try {
            load(folder, bad, overrides);
            ADD_FAILURE() << "accepted: " << expected;
        } catch (const InputError& error) {
            EXPECT_THAT(error.what(), ::testing::StartsWith(bad.string() + ": "));
            EXPECT_THAT(error.what(), HasSubstr(expected));
        }
    };
    refused(good.substr(0, good.size() / 2), "truncated");
    std::string flipped = good;
    flipped[good.size() / 2] ^= 0x10;
    refused(flipped, "checksum does not match");
    refused("not a checkpoint at all", "not a cgdem checkpoint");
    refused("", "not a cgdem checkpoint");
    refused(good, "another mesh: 32 cells and", {"mesh.size=0.05"});
    refused(good, "incompatible config: gas.density = 1.184 in the checkpoint, 1.3 in this case", {"gas.density=1.3"});
    // What may change between a run and its restart does not matter.
    EXPECT_EQ(load(folder, result.lastCheckpoint, {"time.end=5", "output.vtk_interval=0.1"}).step, 5);
}

// The child process of the SIGINT test: the test binary re-executed with only this test selected and the
// case folder in the environment (a fork of a process that already runs TBB threads is not safe; a fresh
// exec is, and `cgdem run` cannot run the test effect). On its own it has nothing to do.
// Disabled so that the suite does not run it on its own; the parent re-executes this binary with it enabled.
TEST(ChildRun, DISABLED_RunsTheCaseNamedInTheEnvironmentUntilStopped) {
    const char* folder = std::getenv("CGDEM_TEST_CHILD_CASE");
    ASSERT_NE(folder, nullptr) << "runs only as the child of Checkpoint.SigintStopsARunCleanlyWithALoadableCheckpoint";
    const io::RunResult r = run(folder, fs::path(folder) / "out", 1000.0);   // 10^6 steps: never reached
    std::fflush(nullptr);
    _exit(r.stopSignal != 0 ? 128 + r.stopSignal : 0);
}

TEST(Checkpoint, SigintStopsARunCleanlyWithALoadableCheckpoint) {
    const fs::path folder = runtest::writeTestCase(cgdem::test::testFolder() / "sigint", "[output]\nvtk_interval = 0\n");
    const fs::path out = folder / "out";
    fs::remove_all(out);
    const std::string env = "CGDEM_TEST_CHILD_CASE=" + folder.string();
    const std::string self = fs::read_symlink("/proc/self/exe").string();
    const char* argv[] = {self.c_str(), "--gtest_filter=ChildRun.*", "--gtest_also_run_disabled_tests", nullptr};
    std::vector<char*> envp;
    for (char** e = environ; *e; ++e) envp.push_back(*e);
    envp.push_back(const_cast<char*>(env.c_str()));
    envp.push_back(nullptr);
    pid_t child = 0;
    ASSERT_EQ(posix_spawn(&child, self.c_str(), nullptr, nullptr, const_cast<char**>(argv), envp.data()), 0);
    // Wait until it is stepping (probes.csv has rows), then interrupt it.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
        std::ifstream in(out / "probes.csv");
        const auto lines = std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n');
        if (lines > 20) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ASSERT_EQ(kill(child, SIGINT), 0);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 130);   // 128 + SIGINT, after the clean stop

    const auto summary = io::SummaryJson::read(out / "summary.json");
    EXPECT_EQ(summary.at("interrupted.signal").get<int>(), SIGINT);
    const long steps = summary.at("time.steps_gas").get<long>();
    EXPECT_GT(steps, 19);
    EXPECT_LT(steps, 1000000);
    // Loadable: the checkpoint restores the step the summary reports, and a restart continues from it.
    EXPECT_EQ(load(folder, out / "checkpoint_a.bin").step, steps);
    const double stoppedAt = summary.at("time.end_s").get<double>();
    const io::RunResult resumed = run(folder, out, stoppedAt + 0.005, out / "checkpoint_a.bin");
    EXPECT_EQ(resumed.restartStep, steps);
    EXPECT_EQ(resumed.steps, steps + 5);
    EXPECT_EQ(resumed.lastCheckpoint.filename(), "checkpoint_b.bin");   // the restart file is kept
}
