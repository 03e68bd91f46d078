// A packed bed of a few thousand parcels settling in a box mesh: it comes to rest with
// small overlap, the trajectories are bitwise identical for 1 and 2 threads, and the parcel accounting
// balances.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include "DemTestSupport.hpp"
#include "engine/dem/CoarseGraining.hpp"
#include "engine/dem/Filling.hpp"

using namespace cgdem;
using namespace cgdem::dem;

namespace {
constexpr double d0 = 2e-3;

DemSettings bedSettings() {
    DemSettings s = demtest::baseSettings("hertz_mindlin", 0.1, 0.3);
    s.gravity = Vec3(0, 0, -9.81);
    s.youngsModulus = 1e7;
    s.rollingFriction = 0.1;    // damps rolling so the bed comes to rest quickly
    s.rollingModel = "epsd";
    return s;
}

struct Bed {
    demtest::BoxWalls box = demtest::makeBoxWalls(Vec3::Zero(), Vec3(0.03, 0.03, 0.05), {3, 3, 5});
    std::unique_ptr<DemSystem> dem;
    std::unique_ptr<WallContacts> walls;
    double dt = 0.0;
    explicit Bed(std::size_t count) {
        const DemSettings s = bedSettings();
        dem = std::make_unique<DemSystem>(s);
        walls = std::make_unique<WallContacts>(*dem, box.surface);
        fillBox(*dem, {Vec3::Zero(), Vec3(0.03, 0.03, 0.05)}, count, d0, 7);
        dt = 0.2 * rayleighTime(0.5 * d0, s.density, s.youngsModulus, s.poissonRatio);
    }
};
} // namespace

TEST(DemBed, SettlesToRestWithSmallOverlap) {
    Bed bed(2000);
    // Kinetic energy scale: what the parcels gain falling through the fill height.
    double peak = 0.0;
    const long steps = static_cast<long>(0.3 / bed.dt);
    for (long k = 0; k < steps; ++k) {
        bed.dem->step(bed.dt, k);
        if (k % 50 == 0) peak = std::max(peak, bed.dem->kineticEnergy());
    }
    ASSERT_GT(peak, 0.0);
    const double finalEnergy = bed.dem->kineticEnergy();
    std::printf("2000 parcels, %ld steps of %.3g s: KE %.3g -> %.3g J, max overlap %.4f d, %ld rebuilds\n", steps,
                bed.dt, peak, finalEnergy, bed.dem->maxOverlapRelative(), bed.dem->neighbours.builds);
    EXPECT_LT(finalEnergy, 1e-6 * peak);
    EXPECT_LT(bed.dem->maxOverlapRelative(), 0.01);
    EXPECT_EQ(bed.dem->parcels.size(), 2000u);
    for (std::size_t i = 0; i < bed.dem->parcels.size(); ++i) {
        const Vec3& x = bed.dem->parcels.position[i];
        ASSERT_TRUE(x.z() > 0.0 && x.z() < 0.05 && x.x() > 0.0 && x.x() < 0.03) << "parcel left the box";
    }
}

TEST(DemBed, OneAndTwoThreadsBitwiseIdentical) {
    auto run = [](int threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        Bed bed(1500);
        for (long k = 0; k < 1500; ++k) bed.dem->step(bed.dt, k);
        std::vector<double> state;
        for (std::size_t i = 0; i < bed.dem->parcels.size(); ++i)
            for (int d = 0; d < 3; ++d) {
                state.push_back(bed.dem->parcels.position[i][d]);
                state.push_back(bed.dem->parcels.velocity[i][d]);
                state.push_back(bed.dem->parcels.angularVelocity[i][d]);
            }
        return state;
    };
    const auto one = run(1), two = run(2);
    ASSERT_EQ(one.size(), two.size());
    std::size_t differing = 0;
    for (std::size_t k = 0; k < one.size(); ++k) differing += one[k] != two[k];
    EXPECT_EQ(differing, 0u);
}

TEST(DemBed, AccountingBalances) {
    Bed bed(300);
    for (long k = 0; k < 200; ++k) bed.dem->step(bed.dt, k);
    std::vector<char> exitMask(bed.dem->parcels.size(), 0), lostMask(bed.dem->parcels.size() - 10, 0);
    for (std::size_t i = 0; i < 10; ++i) exitMask[3 * i] = 1;
    bed.dem->remove(exitMask, true);
    for (std::size_t i = 0; i < 4; ++i) lostMask[7 * i + 1] = 1;
    bed.dem->remove(lostMask, false);
    bed.dem->insert(Vec3(0.015, 0.015, 0.055), Vec3::Zero(), d0);
    for (long k = 0; k < 200; ++k) bed.dem->step(bed.dt, k);   // history and walls follow the removal
    const DemCounters& c = bed.dem->counters;
    EXPECT_EQ(c.inserted, 301);
    EXPECT_EQ(c.exited, 10);
    EXPECT_EQ(c.lost, 4);
    EXPECT_EQ(c.inserted - c.exited - c.lost, static_cast<long long>(bed.dem->parcels.size()));
}

TEST(DemBed, NanStopsWithParcelIdAndStep) {
    Bed bed(50);
    bed.dem->step(bed.dt, 0);
    bed.dem->parcels.velocity[17].x() = NAN;
    const ParcelId id = bed.dem->parcels.id[17];
    try {
        bed.dem->step(bed.dt, 42);
        FAIL() << "a NaN must stop the run";
    } catch (const InstabilityError& e) {
        EXPECT_NE(std::string(e.what()).find("DEM step 42"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("parcel id " + std::to_string(id)), std::string::npos) << e.what();
    }
}

#include "engine/graph/Scene.hpp"

TEST(DemBed, EffectBuildsTheSubstepGraphFromTheScene) {
    CaseParams params;
    params.particles.emplace();
    params.particles->diameter = d0;
    params.particles->rollingFriction = 0.0;
    graph::SimulationState state;
    const graph::Scene scene = graph::Scene::fromParams(params);
    ASSERT_TRUE(scene.has("dem"));
    graph::StepGraph g = graph::StepGraph::build(scene, params, state);
    ASSERT_NE(g.dem(), nullptr);
    std::vector<std::string> names;
    for (const auto& t : g.dem()->tasks()) names.push_back(t.name);
    EXPECT_EQ(names, (std::vector<std::string>{"dem.drift", "dem.neighbours", "dem.pair_contacts", "dem.gather",
                                               "dem.integrate"}))
        << "no rolling node at rolling_friction = 0, no wall node without a mesh";
    ASSERT_EQ(state.memory.size(), 1u);
    CaseParams rolling = params;
    rolling.particles->rollingFriction = 0.01;
    graph::SimulationState state2;
    graph::StepGraph g2 = graph::StepGraph::build(graph::Scene::fromParams(rolling), rolling, state2);
    bool hasRolling = false;
    for (const auto& t : g2.dem()->tasks()) hasRolling |= t.name == "dem.rolling";
    EXPECT_TRUE(hasRolling);
}
