// DEM checkpoint/restart (bitwise continuation): a pure-DEM run of 2N coupling steps and a run of N steps
// restarted for N more write byte-identical parcels_*.vtp files, and the restarted process provably
// computed only the second half. The case exercises every piece of carried state: parcels pouring onto
// walls (wall history slots), friction (tangential springs), EPSD rolling resistance (rolling springs),
// spatial sorting between rebuilds, restitution < 1.
#include "TestFolder.hpp"
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <sstream>
#include <fstream>
#include <iterator>

#include "engine/dem/DemCheckpoint.hpp"
#include "engine/dem/DemSetup.hpp"
#include "engine/dem/WallContacts.hpp"
#include "engine/graph/CheckpointStream.hpp"
#include "engine/graph/Simulation.hpp"
#include "io/CaseMesh.hpp"
#include "io/CaseRun.hpp"
#include "io/Checkpoint.hpp"
#include "io/Config.hpp"
#include "io/SummaryJson.hpp"
#include "mesh/InputError.hpp"
#include "CgdemProcess.hpp"
#include "RunFolder.hpp"

using namespace cgdem;
namespace fs = std::filesystem;

namespace {
using cgdem::test::readWholeFile;

constexpr double kEnd = 0.2;   // 200 coupling steps of 1 ms (pure DEM pacing step): the pour has landed at the half

// 600 parcels of 4 mm poured into the demo box (50 x 50 x 200 mm, 25 mm hexahedra), all boundaries solid.
fs::path writeCase(const fs::path& folder) {
    fs::create_directories(folder);
    std::ofstream(folder / "case.toml")
        << "[mesh]\nfile = \"" << CGDEM_SOURCE_DIR << "/cases/demo/demo.geo\"\nsize = 0.025\nelements = \"hex\"\n\n"
        << "[boundary.inlet]\ntype = \"wall\"\n\n[boundary.outlet]\ntype = \"wall\"\n\n[boundary.walls]\ntype = \"wall\"\n\n"
        << "[particles]\ndensity = 2500\ndiameter = 0.004\ncount = 600\ncount_of = \"parcels\"\n"
        << "fill = \"box [0.002,0.002,0.002] [0.048,0.048,0.05]\"\nrestitution = 0.5\nfriction = 0.3\n"
        << "rolling_friction = 0.05\nrolling_model = \"epsd\"\n\n"
        << "[time]\nend = " << kEnd << "\n\n[output]\nvtk_interval = 0.05\ncheckpoint_interval = 0.03\n";
    return folder;
}

using cgdem::test::runFolder;

} // namespace

TEST(DemRestart, ContinuesBitwiseIdentically) {
    const fs::path folder = writeCase(cgdem::test::testFolder() / "restart");
    const fs::path whole = folder / "whole", split = folder / "split";
    fs::remove_all(whole);
    fs::remove_all(split);
    const io::RunResult a = runFolder(folder, whole, kEnd);
    const io::RunResult first = runFolder(folder, split, 0.5 * kEnd);
    ASSERT_EQ(first.steps, 100);
    ASSERT_FALSE(first.lastCheckpoint.empty());
    const io::RunResult second = runFolder(folder, split, kEnd, first.lastCheckpoint);
    EXPECT_EQ(second.restartStep, 100);
    EXPECT_EQ(second.steps, 200);
    EXPECT_EQ(a.steps, 200);

    // The restart happened: the second process computed only the DEM sub-steps of the last 100 steps.
    const auto sWhole = io::SummaryJson::read(whole / "summary.json"), sSplit = io::SummaryJson::read(split / "summary.json");
    const double subSteps = sWhole.at("time.steps_dem").get<double>();
    ASSERT_GT(subSteps, 200.0);
    EXPECT_EQ(sWhole.at("dem.steps_in_process").get<double>(), subSteps);
    EXPECT_EQ(sSplit.at("dem.steps_in_process").get<double>(), 0.5 * subSteps);
    EXPECT_EQ(sSplit.at("restart.from_step").get<long>(), 100);

    // The parcels moved after the checkpoint (the comparison is not of a frozen state) ...
    const std::string atCheckpoint = readWholeFile(whole / "parcels_000002.vtp"), final = readWholeFile(whole / "parcels_000004.vtp");
    ASSERT_GT(final.size(), 10000u);
    EXPECT_FALSE(atCheckpoint == final);
    // ... and every snapshot after the restart is byte for byte the uninterrupted run's.
    for (const char* file : {"parcels_000003.vtp", "parcels_000004.vtp", "case.pvd"})
        EXPECT_TRUE(readWholeFile(whole / file) == readWholeFile(split / file)) << file << " differs after the restart";
    for (const char* key : {"conservation", "health", "parcels"})
        EXPECT_EQ(sWhole.document().at(key), sSplit.document().at(key)) << key;
    EXPECT_EQ(sSplit.at("conservation.parcels_lost").get<long>(), 0);
    // The final checkpoints hold the same state, bit for bit.
    EXPECT_TRUE(readWholeFile(a.lastCheckpoint) == readWholeFile(second.lastCheckpoint)) << "the final checkpoints differ";
}

// Parcels leaving through an outlet in the very step a checkpoint ends empty the DEM's near-wall list while
// the wall contacts still hold the slots of the last wall pass: the restart must take that state (it was
// refused, "walls.near_ids holds N entries, expected 0") and continue bitwise.
TEST(DemRestart, ContinuesAfterParcelsLeftInTheCheckpointStep) {
    const fs::path folder = cgdem::test::testFolder() / "exits";
    fs::create_directories(folder);
    std::ofstream(folder / "case.toml")
        << "[mesh]\nfile = \"" << CGDEM_SOURCE_DIR << "/cases/demo/demo.geo\"\nsize = 0.025\nelements = \"hex\"\n\n"
        << "[boundary.inlet]\ntype = \"pressure_outlet\"\n\n[boundary.outlet]\ntype = \"wall\"\n\n[boundary.walls]\ntype = \"wall\"\n\n"
        << "[particles]\ndensity = 2500\ndiameter = 0.004\ncount = 600\ncount_of = \"parcels\"\n"
        << "fill = \"box [0.002,0.002,0.002] [0.048,0.048,0.05]\"\nrestitution = 0.5\n\n"
        << "[time]\nend = 0.1\n\n[output]\nvtk_interval = 0.05\n";
    const fs::path whole = folder / "whole", split = folder / "split";
    fs::remove_all(whole);
    fs::remove_all(split);
    const io::RunResult a = runFolder(folder, whole, 0.1);
    const io::RunResult first = runFolder(folder, split, 0.05);
    ASSERT_FALSE(first.lastCheckpoint.empty());
    const auto atHalf = io::SummaryJson::read(split / "summary.json");
    const long exitedAtHalf = atHalf.at("conservation.parcels_exited").get<long>();
    ASSERT_GT(exitedAtHalf, 0) << "the bed must be draining through the floor at the checkpoint";
    const io::RunResult second = runFolder(folder, split, 0.1, first.lastCheckpoint);
    EXPECT_EQ(second.restartStep, first.steps);
    const auto sWhole = io::SummaryJson::read(whole / "summary.json"), sSplit = io::SummaryJson::read(split / "summary.json");
    EXPECT_GT(sWhole.at("conservation.parcels_exited").get<long>(), exitedAtHalf);
    for (const char* key : {"conservation", "parcels"})
        EXPECT_EQ(sWhole.document().at(key), sSplit.document().at(key)) << key;
    EXPECT_TRUE(readWholeFile(whole / "parcels_000002.vtp") == readWholeFile(split / "parcels_000002.vtp"))
        << "the last snapshot differs after the restart";
}

TEST(DemRestart, CheckpointCarriesContactHistory) {
    // The state at the checkpoint has what the section must carry: tangential and rolling springs between
    // parcels and at walls. Restoring it into a fresh state and saving again gives the same bytes.
    const fs::path folder = writeCase(cgdem::test::testFolder() / "history");
    fs::remove_all(folder / "out");
    const io::RunResult result = runFolder(folder, folder / "out", 0.5 * kEnd);
    const CaseParams params = io::loadConfig(folder);
    graph::Simulation simulation(params, io::loadCaseMesh(params));
    auto& state = simulation.state();
    state.checkpointSections.push_back({"io.output", [](std::ostream&) {}, [](std::istream& in) { in.ignore(4); }});
    state.checkpointSections.push_back({"io.statistics", [](std::ostream&) {}, [](std::istream& in) {
        in.ignore(std::numeric_limits<std::streamsize>::max()); in.clear(); }});
    io::readCheckpoint(result.lastCheckpoint, state, io::physicsFingerprint(params));
    const dem::DemSystem& dem = *state.find<dem::DemSystem>();
    EXPECT_EQ(dem.stepsInProcess(), 0);
    EXPECT_GT(dem.stepsDone(), 0);
    auto nonZero = [](const std::vector<dem::Vec3>& v) {
        return std::count_if(v.begin(), v.end(), [](const dem::Vec3& x) { return x != dem::Vec3::Zero(); });
    };
    EXPECT_GT(nonZero(dem.pairs.tangentialSpring), 300);
    EXPECT_GT(nonZero(dem.pairs.rollingSpring), 300);
    ASSERT_NE(state.find<dem::WallContacts>(), nullptr);
    long wallContacts = 0;
    for (std::size_t i = 0; i < dem.parcels.size(); ++i) wallContacts += state.find<dem::WallContacts>()->contactsOf(i);
    EXPECT_GT(wallContacts, 50);

    std::ostringstream again(std::ios::binary);
    const auto section = std::find_if(state.checkpointSections.begin(), state.checkpointSections.end(),
                                      [](const auto& s) { return s.name == "dem"; });
    ASSERT_NE(section, state.checkpointSections.end());
    section->save(again);
    const std::string image = readWholeFile(result.lastCheckpoint);
    EXPECT_NE(image.find(again.str()), std::string::npos) << "the reloaded DEM section does not save to the same bytes";
}

TEST(DemRestart, TruncatedOrUnbalancedSectionsAreRefused) {
    const fs::path folder = writeCase(cgdem::test::testFolder() / "refuse");
    const CaseParams params = io::loadConfig(folder);
    graph::Simulation simulation(params, io::loadCaseMesh(params));
    dem::DemSystem& dem = *simulation.state().find<dem::DemSystem>();
    ASSERT_EQ(dem.parcels.size(), 600u);
    std::ostringstream out(std::ios::binary);
    dem.saveCheckpoint(out);
    const std::string bytes = out.str();
    for (const std::size_t keep : {bytes.size() / 3, bytes.size() - 1}) {
        std::istringstream in(bytes.substr(0, keep), std::ios::binary);
        EXPECT_THROW(dem.loadCheckpoint(in), std::runtime_error) << "accepted " << keep << " of " << bytes.size() << " bytes";
    }
    // A pair column emptied (as a checkpoint of the scene without rolling resistance holds it) while pairs
    // exist: refused by name, never read past by the pair pass.
    simulation.run(0.02);
    ASSERT_GT(dem.neighbours.pairCount(), 0u);
    const auto rollingSpring = dem.pairs.rollingSpring;
    dem.pairs.rollingSpring.clear();
    std::ostringstream emptied(std::ios::binary);
    dem.saveCheckpoint(emptied);
    std::istringstream emptiedIn(emptied.str(), std::ios::binary);
    try {
        dem.loadCheckpoint(emptiedIn);
        ADD_FAILURE() << "a checkpoint without the rolling springs of its pairs was accepted";
    } catch (const std::runtime_error& error) {
        EXPECT_NE(std::string(error.what()).find("DEM column 'pairs.rolling_spring' holds 0 entries, expected"), std::string::npos)
            << error.what();
    }
    dem.pairs.rollingSpring = rollingSpring;
    dem.counters.inserted += 1;   // the counters no longer balance the parcels present
    std::ostringstream unbalanced(std::ios::binary);
    dem.saveCheckpoint(unbalanced);
    std::istringstream in(unbalanced.str(), std::ios::binary);
    EXPECT_THROW(dem.loadCheckpoint(in), std::runtime_error);
}
