// Pure DEM in the flat-backed semi-circular column (cases/psri_semicircular/psri.geo: hex-dominant
// extrusion with prisms, faceted curved wall) at a large coarse-graining factor, l = 150, PBCG-L3 with
// the automatic step. Parcels start at rest and apart, so energy conservation bounds the run: at every
// step the kinetic energy cannot exceed the potential energy released so far, M g (z̄_0 − z̄(t)), and no
// parcel can leave through a wall.
//
// This scene used to explode (thousands of parcels lost within 3 ms) for two reasons, each tested here:
//  - the fill accepted a sphere when its centre and 14 points of its surface were in the mesh, so on the
//    flat facets of the curved wall parcels started with wall overlaps of up to 8 % of their diameter;
//  - the automatic step was 0.2 Δt_R of the parcel, but an L3 contact is l times stiffer and sqrt(l)
//    times more damped than a parcel-sized particle's (Jurtz et al. 2020, Eq. 3): 1.8e-4 s where velocity Verlet
//    is unstable above ~1.5e-5 s.
#include "TestFolder.hpp"
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "engine/dem/DemSystem.hpp"
#include "engine/dem/WallContacts.hpp"
#include "engine/graph/Simulation.hpp"
#include "io/CaseMesh.hpp"
#include "io/Config.hpp"
#include "mesh/WallSurface.hpp"

using namespace cgdem;
using dem::Vec3;
namespace fs = std::filesystem;

namespace {

// 4 500 parcels of 9.6 mm (l = 150 of 64 µm FCC) at about 25 % solids in the lowest 0.25 m, 3 cm cells.
fs::path writeColumn(const std::string& name, double end) {
    const fs::path dir = cgdem::test::testFolder() / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::copy_file(fs::path(CGDEM_SOURCE_DIR) / "cases/psri_semicircular/psri.geo", dir / "psri.geo");
    std::ofstream(dir / "case.toml")
        << "[case]\nname = \"curved_column\"\n[mesh]\nfile = \"psri.geo\"\nsize = 0.03\n"
           "[boundary.inlet]\ntype = \"wall\"\n[boundary.outlet]\ntype = \"pressure_outlet\"\n"
           "[boundary.walls]\ntype = \"wall\"\n"
           "[particles]\ndensity = 1200.0\ndiameter = 64e-6\ncount = 4500\ncount_of = \"parcels\"\n"
           "fill = \"below 0.25\"\ncontact = \"hertz_mindlin\"\nyoungs_modulus = 1e6\npoisson_ratio = 0.3\n"
           "restitution = 0.5\nfriction = 0.6\nrolling_friction = 0.001\n"
           "[coarse_graining]\nscale_factor = 150\ncontact_scaling = \"l3\"\ntime_step_basis = \"parcel\"\n"
           "[time]\nend = " << end << "\n[output]\nvtk_interval = 0\n";
    return dir;
}

double meanHeight(const dem::ParcelArrays& parcels) {
    double sum = 0.0;
    for (const Vec3& x : parcels.position) sum += x.z();
    return parcels.size() == 0 ? 0.0 : sum / static_cast<double>(parcels.size());
}

double totalMass(const dem::ParcelArrays& parcels) {
    double mass = 0.0;
    for (double m : parcels.mass) mass += m;
    return mass;
}

} // namespace

// The fill keeps every parcel clear of every boundary triangle (curved facets included).
TEST(DemCurvedColumn, FillStartsEveryParcelClearOfTheWalls) {
    const CaseParams params = io::loadConfig(writeColumn("fill", 1e-9) / "case.toml");
    graph::Simulation simulation(params, io::loadCaseMesh(params));
    const auto& state = simulation.state();
    const dem::DemSystem* dem = state.find<dem::DemSystem>();
    ASSERT_NE(dem, nullptr);
    ASSERT_EQ(dem->parcels.size(), 4500u);
    std::vector<std::string> patches;
    for (const auto& patch : state.mesh->patches) patches.push_back(patch.name);
    const mesh::WallSurface surface(*state.mesh, patches);
    double worst = std::numeric_limits<double>::infinity();   // min over parcels of (distance − r) / d
    for (std::size_t i = 0; i < dem->parcels.size(); ++i) {
        const Vec3& x = dem->parcels.position[i];
        const double r = dem->parcels.radius[i];
        for (mesh::Index t = 0; t < surface.nTriangles(); ++t) {
            const auto& tv = surface.triangleVertices[t];
            const auto q = dem::closestPointOnTriangle(x, surface.vertices[tv[0]], surface.vertices[tv[1]],
                                                       surface.vertices[tv[2]]);
            worst = std::min(worst, ((q.point - x).norm() - r) / (2.0 * r));
        }
    }
    EXPECT_GE(worst, 0.0) << "a parcel starts overlapping a boundary triangle by " << -worst << " of its diameter";
}

// 20 ms of free fall onto the distributor: every bottom parcel lands (a fall of up to 2 mm), none is lost,
// and the kinetic energy stays below the potential energy released at every step.
TEST(DemCurvedColumn, LargeScaleFactorL3SettlesWithoutGainingEnergy) {
    const CaseParams params = io::loadConfig(writeColumn("settle", 0.02) / "case.toml");
    graph::Simulation simulation(params, io::loadCaseMesh(params));
    const auto& state = simulation.state();
    const dem::DemSystem& dem = *state.find<dem::DemSystem>();
    const double mass = totalMass(dem.parcels), z0 = meanHeight(dem.parcels), g = 9.81;
    double worstExcess = -std::numeric_limits<double>::infinity();   // max of KE − released PE [J]
    double maxKinetic = 0.0, maxOverlap = 0.0;
    simulation.run(params.time.end, [&](const graph::StepContext&) {
        const double released = mass * g * (z0 - meanHeight(dem.parcels));
        const double kinetic = dem.kineticEnergy();
        worstExcess = std::max(worstExcess, kinetic - released);
        maxKinetic = std::max(maxKinetic, kinetic);
        maxOverlap = std::max(maxOverlap, dem.maxOverlapRelative());
    });
    std::printf("curved column l = 150: dt %.3g s, %ld DEM steps, max KE %.3g J, worst KE − ΔPE %.3g J, max overlap "
                "%.3g, lost %lld\n",
                dem.settings().dt, dem.stepsDone(), maxKinetic, worstExcess, maxOverlap, dem.counters.lost);
    EXPECT_EQ(dem.counters.lost, 0) << "no parcel leaves through a wall";
    EXPECT_EQ(dem.parcels.size(), 4500u);
    // The rounding of the two sums is far below 1e-6 J (M g Δz̄ is about 1e-3 J here).
    EXPECT_LE(worstExcess, 1e-6) << "kinetic energy above the potential energy released";
    EXPECT_LT(maxOverlap, 0.01) << "overlaps of a settling bed stay below 1 % of the diameter";
    EXPECT_GT(maxOverlap, 0.0) << "the parcels reached the distributor";
}
