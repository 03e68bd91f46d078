// The residence-time effect (engine/tracking/ResidenceTimeEffect.cpp), against closed forms:
//  * parcels at rest (no gravity, no contacts) accumulate exactly the run's time if their centre lies in the
//    region and nothing otherwise;
//  * a single parcel in free fall from rest through a slab z_a < z < z_b accumulates the time between its
//    crossings, sqrt(2 (z0 - z_a) / g) - sqrt(2 (z0 - z_b) / g), to within one DEM step (velocity Verlet
//    is exact for a constant force, the sub-step quadrature is the only error);
//  * the column is checkpointed: a restarted run continues it bitwise;
//  * the section without [particles] is refused, naming it and its effect.
#include "RunFolder.hpp"
#include "TestFolder.hpp"
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/graph/Simulation.hpp"
#include "io/CaseMesh.hpp"
#include "io/CaseRun.hpp"
#include "io/Config.hpp"
#include "io/SummaryJson.hpp"

using namespace cgdem;
namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace {
// The demo box (50 x 50 x 200 mm, 25 mm hexahedra), every boundary solid.
fs::path writeCase(const fs::path& folder, const std::string& particles, const std::string& region, double gravity) {
    fs::create_directories(folder);
    std::ofstream(folder / "case.toml")
        << "[case]\ngravity = [0, 0, " << -gravity << "]\n\n"
        << "[mesh]\nfile = \"" << CGDEM_SOURCE_DIR << "/cases/demo/demo.geo\"\nsize = 0.025\nelements = \"hex\"\n\n"
        << "[boundary.inlet]\ntype = \"wall\"\n\n[boundary.outlet]\ntype = \"wall\"\n\n[boundary.walls]\ntype = \"wall\"\n\n"
        << particles << "\n[residence_time]\nregion = \"" << region << "\"\n\n[time]\nend = 0.1\n";
    return folder;
}

struct Finished {
    std::vector<double> residence;
    std::vector<Eigen::Vector3d> position;
    double demStep = 0.0;
    int substeps = 0;
};

Finished runFor(const fs::path& folder, double end) {
    const CaseParams params = io::loadConfig(folder);
    graph::Simulation simulation(params, io::loadCaseMesh(params));
    simulation.run(end);
    graph::FieldStore& fields = simulation.state().fields;
    return {fields.field<double>("tracking.residence_time").values(), fields.field<Eigen::Vector3d>("dem.position").values(),
            simulation.stepping().demDt, simulation.stepping().demSubsteps};
}
} // namespace

TEST(ResidenceTime, ParcelsAtRestAccumulateTheRunTimeInsideTheRegionOnly) {
    const fs::path folder = writeCase(cgdem::test::testFolder() / "rest",
                                      "[particles]\ndensity = 2500\ndiameter = 0.003\ncount = 200\ncount_of = \"parcels\"\n"
                                      "fill = \"box [0.005,0.005,0.005] [0.045,0.045,0.1]\"\n",
                                      "box [0, 0, 0] [0.05, 0.05, 0.05]", 0.0);
    const Finished f = runFor(folder, 0.1);
    ASSERT_EQ(f.residence.size(), 200u);
    int inside = 0;
    for (std::size_t i = 0; i < f.residence.size(); ++i) {
        if (f.position[i].z() <= 0.05) {
            ++inside;
            EXPECT_NEAR(f.residence[i], 0.1, 1e-12) << "parcel " << i << " at z = " << f.position[i].z();
        } else {
            EXPECT_EQ(f.residence[i], 0.0) << "parcel " << i << " at z = " << f.position[i].z();
        }
    }
    EXPECT_GT(inside, 30);
    EXPECT_LT(inside, 170);
}

TEST(ResidenceTime, AFallingParcelIsTimedThroughASlabToWithinOneDemStep) {
    const double g = 9.81, z0 = 0.15, za = 0.05, zb = 0.12;
    // One parcel placed at rest with its centre at z0 (a fill box just around it).
    const fs::path folder = writeCase(cgdem::test::testFolder() / "fall",
                                      "[particles]\ndensity = 2500\ndiameter = 0.003\ncount = 1\ncount_of = \"parcels\"\n"
                                      "fill = \"box [0.0234,0.0234,0.1484] [0.0266,0.0266,0.1516]\"\n",
                                      "box [0, 0, 0.05] [0.05, 0.05, 0.12]", g);
    const double end = 0.15;                  // it falls 0.110 m: through the slab, and still above the floor
    const Finished f = runFor(folder, end);
    ASSERT_EQ(f.residence.size(), 1u);
    ASSERT_GT(f.position[0].z(), 0.0015) << "the parcel must not have reached the floor";
    // The fill placed the centre within 0.16 mm of z0; its start follows from the end (free fall from rest).
    const double zStart = f.position[0].z() + 0.5 * g * end * end;
    EXPECT_NEAR(zStart, z0, 2e-4);
    const double expected = std::sqrt(2.0 * (zStart - za) / g) - std::sqrt(2.0 * (zStart - zb) / g);
    EXPECT_NEAR(f.residence[0], expected, 1.01 * f.demStep) << "DEM step " << f.demStep;
    EXPECT_GT(f.residence[0], 0.05);
}

TEST(ResidenceTime, ARestartContinuesTheColumnBitwise) {
    const fs::path folder = writeCase(cgdem::test::testFolder() / "restart",
                                      "[particles]\ndensity = 2500\ndiameter = 0.004\ncount = 300\ncount_of = \"parcels\"\n"
                                      "fill = \"box [0.002,0.002,0.002] [0.048,0.048,0.1]\"\n",
                                      "box [0, 0, 0] [0.05, 0.05, 0.03]", 9.81);
    // Every run ends with a checkpoint, which the split run restarts from.
    auto run = [&](const fs::path& out, double end, const fs::path& restart) { return cgdem::test::runFolder(folder, out, end, restart); };
    fs::remove_all(folder / "whole");
    fs::remove_all(folder / "split");
    run(folder / "whole", 0.1, {});
    const io::RunResult first = run(folder / "split", 0.05, {});
    ASSERT_FALSE(first.lastCheckpoint.empty());
    run(folder / "split", 0.1, first.lastCheckpoint);
    const auto whole = io::SummaryJson::read(folder / "whole" / "summary.json");
    const auto split = io::SummaryJson::read(folder / "split" / "summary.json");
    const double mean = whole.at("tracking.mean_residence_time_s").get<double>();
    EXPECT_GT(mean, 0.0);
    EXPECT_EQ(split.at("tracking.mean_residence_time_s").get<double>(), mean) << "bitwise, after the restart";
}

TEST(ResidenceTime, TheSectionWithoutParticlesIsRefused) {
    const fs::path folder = cgdem::test::testFolder() / "no_particles";
    fs::create_directories(folder);
    std::ofstream(folder / "case.toml")
        << "[mesh]\nfile = \"" << CGDEM_SOURCE_DIR << "/cases/demo/demo.geo\"\nsize = 0.025\nelements = \"hex\"\n\n"
        << "[boundary.inlet]\ntype = \"velocity_inlet\"\nvelocity = [0, 0, 0.1]\n\n[boundary.outlet]\ntype = \"pressure_outlet\"\n\n"
        << "[boundary.walls]\ntype = \"wall\"\n\n[gas]\ndt = 1e-3\n\n[residence_time]\nregion = \"box [0,0,0] [1,1,1]\"\n\n"
        << "[time]\nend = 0.01\n";
    const CaseParams params = io::loadConfig(folder);
    try {
        graph::Simulation simulation(params, io::loadCaseMesh(params));
        FAIL() << "a [residence_time] without parcels was accepted";
    } catch (const std::invalid_argument& error) {
        EXPECT_THAT(error.what(), HasSubstr("[residence_time] is set but its effect tracking.residence_time is not part of this scene"));
    }
}
