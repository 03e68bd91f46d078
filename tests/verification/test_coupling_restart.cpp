// Reproducibility of a coupled CFD-CGDEM run (restarts continue bitwise, results must not depend
// on the thread count). A small bubbling bed (1500 parcels of 3 mm in 5 x 5 x 20 cells of 10 mm, air at
// 1.6 m/s) exercises every piece of state the coupling carries from one gas step to the next: the
// voidage of the two previous steps (d(eps)/dt of the gas continuity equation), the exchange coefficient
// and explicit source the gas step reads from the previous coupling step, and the held fluid force the
// DEM sub-steps add.
//   Restart: 2N gas steps in one process ≡ N steps, checkpoint, restart in a new state, N more steps:
//   the snapshots (parcel position and velocity, gas velocity, pressure, voidage, exchange coefficient,
//   all binary float64, so a byte comparison is a bitwise one) and the final checkpoints (which also hold
//   the face fluxes and every time level) are byte for byte the same.
//   Threads: 1 and 2 threads, and two cold starts, give byte-identical snapshots and checkpoints.
#include "TestFolder.hpp"
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>

#include "engine/coupling/CouplingSystem.hpp"
#include "engine/graph/Simulation.hpp"
#include "io/CaseMesh.hpp"
#include "io/CaseRun.hpp"
#include "io/Config.hpp"
#include "io/SummaryJson.hpp"
#include "CgdemProcess.hpp"

using namespace cgdem;
namespace fs = std::filesystem;

namespace {
using cgdem::test::runCgdem;
using cgdem::test::readWholeFile;

constexpr double kGasDt = 5e-4;   // [s]
constexpr long kHalfSteps = 100;   // N
constexpr double kEnd = 2 * kHalfSteps * kGasDt;

// Parcels poured into the lower 40 mm (35 % solids) while air enters at the bottom: the drag, the voidage
// and its rate of change are far from zero and change every step, the parcels collide, and the raised
// min_voidage makes the clamp (and the coupling's run counters of it) act in the packed cells.
fs::path writeCase(const fs::path& folder) {
    fs::create_directories(folder);
    std::ofstream(folder / "case.toml")
        << "[mesh]\nfile = \"" << CGDEM_SOURCE_DIR << "/cases/demo/demo.geo\"\nsize = 0.01\nelements = \"hex\"\n\n"
        << "[boundary.inlet]\ntype = \"velocity_inlet\"\nnormal_velocity = 1.6\n\n"
        << "[boundary.outlet]\ntype = \"pressure_outlet\"\n\n[boundary.walls]\ntype = \"wall\"\n\n"
        << "[particles]\ndensity = 2500\ndiameter = 0.003\ncount = 1500\ncount_of = \"parcels\"\n"
        << "fill = \"box [0.002,0.002,0.002] [0.048,0.048,0.04]\"\nyoungs_modulus = 1e7\nrestitution = 0.9\n"
        << "friction = 0.3\n\n"
        << "[gas]\ndensity = 1.2\nviscosity = 1.8e-5\ndt = " << kGasDt << "\n\n"
        << "[coupling]\ndrag = \"gidaspow\"\nmin_voidage = 0.5\n\n"
        << "[time]\nend = " << kEnd << "\n\n"
        << "[output]\nvtk_interval = " << kHalfSteps * kGasDt / 2 << "\ncheckpoint_interval = " << kHalfSteps * kGasDt << "\n";
    return folder;
}

// A cold start into a fresh output folder.
io::RunResult run(const fs::path& folder, const fs::path& out, double end, int threads) {
    fs::remove_all(out);
    io::RunOptions options;
    options.quiet = true;
    options.threads = threads;
    options.outDir = out;
    options.endTime = end;
    return io::runCase(io::loadConfig(folder), options);
}

// A restart continues the output folder of the run that wrote the checkpoint.
io::RunResult restart(const fs::path& folder, const fs::path& out, double end, const fs::path& checkpoint) {
    io::RunOptions options;
    options.quiet = true;
    options.threads = 2;
    options.outDir = out;
    options.endTime = end;
    options.restartFrom = checkpoint;
    return io::runCase(io::loadConfig(folder), options);
}

// Every file of the run's results that must be the same bit for bit.
void expectSameResults(const fs::path& a, const fs::path& b, const fs::path& checkpointA, const fs::path& checkpointB,
                       const std::vector<std::string>& snapshots) {
    for (const std::string& file : snapshots) {
        const std::string left = readWholeFile(a / file);
        ASSERT_FALSE(left.empty()) << a / file << " missing";
        EXPECT_TRUE(left == readWholeFile(b / file)) << file << " differs between " << a << " and " << b;
    }
    EXPECT_TRUE(readWholeFile(checkpointA) == readWholeFile(checkpointB)) << "the final checkpoints differ: " << checkpointA << ", " << checkpointB;
    const auto sa = io::SummaryJson::read(a / "summary.json"), sb = io::SummaryJson::read(b / "summary.json");
    for (const char* key : {"conservation", "health", "parcels", "coupling", "bed", "statistics"}) {
        // "statistics" exists only once a run passed output.statistics_from.
        ASSERT_EQ(sa.document().contains(key), sb.document().contains(key)) << key;
        if (sa.document().contains(key)) {
            EXPECT_EQ(sa.document().at(key), sb.document().at(key)) << key;
        }
    }
}

} // namespace

TEST(CouplingRestart, ContinuesBitwiseIdentically) {
    const fs::path folder = writeCase(cgdem::test::testFolder() / "restart");
    const fs::path whole = folder / "whole", split = folder / "split";
    const io::RunResult a = run(folder, whole, kEnd, 2);
    ASSERT_EQ(a.steps, 2 * kHalfSteps);
    const io::RunResult first = run(folder, split, 0.5 * kEnd, 2);
    ASSERT_EQ(first.steps, kHalfSteps);
    ASSERT_FALSE(first.lastCheckpoint.empty());

    // A restart that steps nothing reports the checkpointed run's figures: the coupling's run counters
    // (smallest unclamped voidage, clamped and spread cells) come from the checkpoint, not from zero.
    const fs::path noop = folder / "noop";
    fs::remove_all(noop);
    fs::copy(split, noop, fs::copy_options::recursive);
    const io::RunResult idle = restart(folder, noop, 0.5 * kEnd, first.lastCheckpoint);
    EXPECT_EQ(idle.restartStep, kHalfSteps);
    const auto sHalf = io::SummaryJson::read(noop / "summary.json");
    EXPECT_EQ(sHalf.at("dem.steps_in_process").get<double>(), 0.0);
    ASSERT_GT(sHalf.at("coupling.spread_cells_last_step").get<long>(), 0);
    ASSERT_LT(sHalf.at("coupling.min_voidage_unclamped").get<double>(), 1.0);
    const auto sFirst = io::SummaryJson::read(split / "summary.json");
    for (const char* key : {"coupling", "health", "conservation", "bed", "statistics"})
        EXPECT_EQ(sHalf.document().at(key), sFirst.document().at(key)) << key << " after a restart that stepped nothing";

    const io::RunResult second = restart(folder, split, kEnd, first.lastCheckpoint);
    // The restart happened: the second process started at step N and computed only the DEM sub-steps of
    // the last N gas steps.
    EXPECT_EQ(second.restartStep, kHalfSteps);
    EXPECT_EQ(second.steps, 2 * kHalfSteps);
    const auto sWhole = io::SummaryJson::read(whole / "summary.json"), sSplit = io::SummaryJson::read(split / "summary.json");
    EXPECT_EQ(sSplit.at("restart.from_step").get<long>(), kHalfSteps);
    const double subSteps = sWhole.at("time.steps_dem").get<double>();
    ASSERT_GE(subSteps, 2.0 * 2 * kHalfSteps);
    EXPECT_EQ(sWhole.at("dem.steps_in_process").get<double>(), subSteps);
    EXPECT_EQ(sSplit.at("dem.steps_in_process").get<double>(), 0.5 * subSteps);

    // The bed moved after the checkpoint (the comparison is not of a frozen state) ...
    EXPECT_FALSE(readWholeFile(whole / "parcels_000002.vtp") == readWholeFile(whole / "parcels_000004.vtp"));
    EXPECT_FALSE(readWholeFile(whole / "gas_000002.vtu") == readWholeFile(whole / "gas_000004.vtu"));
    // ... and every snapshot after the restart is the uninterrupted run's, bit for bit.
    expectSameResults(whole, split, a.lastCheckpoint, second.lastCheckpoint,
                      {"parcels_000003.vtp", "parcels_000004.vtp", "gas_000003.vtu", "gas_000004.vtu", "case.pvd"});
}

TEST(CouplingRestart, ThreadCountAndColdStartsGiveIdenticalResults) {
    const fs::path folder = writeCase(cgdem::test::testFolder() / "threads");
    const double end = 0.5 * kEnd;
    const io::RunResult one = run(folder, folder / "threads1", end, 1);
    const io::RunResult two = run(folder, folder / "threads2", end, 2);
    const io::RunResult again = run(folder, folder / "threads2_again", end, 2);
    ASSERT_EQ(one.steps, kHalfSteps);
    const std::vector<std::string> snapshots = {"parcels_000001.vtp", "parcels_000002.vtp", "gas_000001.vtu", "gas_000002.vtu"};
    expectSameResults(folder / "threads1", folder / "threads2", one.lastCheckpoint, two.lastCheckpoint, snapshots);
    expectSameResults(folder / "threads2", folder / "threads2_again", two.lastCheckpoint, again.lastCheckpoint, snapshots);
}

TEST(CouplingRestart, DemoBedGivesIdenticalResultsOnOneAndTwoThreads) {
    // The demo bubbling bed (3000 parcels, 4000 cells: several blocks of every parallel loop and
    // deterministic sum) through `cgdem run --threads`, 30 gas steps of the pour.
    const std::string demo = std::string(CGDEM_SOURCE_DIR) + "/cases/demo --quiet --end 0.015 --set output.vtk_interval=0.0075";
    std::vector<fs::path> outs;
    for (const int threads : {1, 2}) {
        const fs::path out = cgdem::test::testFolder() / ("demo_threads" + std::to_string(threads));
        fs::remove_all(out);
        std::string log;
        ASSERT_EQ(runCgdem("run " + demo + " --threads " + std::to_string(threads) + " --out " + out.string(), log), 0) << log;
        outs.push_back(out);
    }
    EXPECT_FALSE(readWholeFile(outs[0] / "parcels_000000.vtp") == readWholeFile(outs[0] / "parcels_000002.vtp")) << "the parcels did not move";
    expectSameResults(outs[0], outs[1], outs[0] / "checkpoint_a.bin", outs[1] / "checkpoint_a.bin",
                      {"parcels_000001.vtp", "parcels_000002.vtp", "gas_000001.vtu", "gas_000002.vtu", "probes.csv"});
}

TEST(CouplingRestart, TruncatedOrForeignCouplingSectionIsRefused) {
    const fs::path folder = writeCase(cgdem::test::testFolder() / "refuse");
    const CaseParams params = io::loadConfig(folder);
    graph::Simulation simulation(params, io::loadCaseMesh(params));
    coupling::CouplingSystem* system = simulation.state().find<coupling::CouplingSystem>();
    ASSERT_NE(system, nullptr);
    const auto& sections = simulation.state().checkpointSections;
    EXPECT_EQ(std::count_if(sections.begin(), sections.end(), [](const auto& s) { return s.name == "coupling"; }), 1);
    std::ostringstream out(std::ios::binary);
    system->saveCheckpoint(out);
    const std::string bytes = out.str();
    {   // a round trip reads exactly what was written
        std::istringstream in(bytes, std::ios::binary);
        EXPECT_NO_THROW(system->loadCheckpoint(in));
        EXPECT_EQ(in.peek(), std::char_traits<char>::eof());
    }
    for (const std::size_t keep : {std::size_t(2), bytes.size() / 2, bytes.size() - 1}) {
        std::istringstream in(bytes.substr(0, keep), std::ios::binary);
        EXPECT_THROW(system->loadCheckpoint(in), std::runtime_error) << "accepted " << keep << " of " << bytes.size() << " bytes";
    }
    std::string otherLayout = bytes;
    otherLayout[0] = static_cast<char>(otherLayout[0] + 1);   // the u32 layout number comes first
    std::istringstream in(otherLayout, std::ios::binary);
    EXPECT_THROW(system->loadCheckpoint(in), std::runtime_error);
}
