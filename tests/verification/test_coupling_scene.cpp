// The coupled scene: with [gas] and [particles] the coupling nodes exist (smoothing and EMMS only when
// asked for), the graph orders them after both branches, and a short bubbling-bed run stays finite with
// the gas seeing the parcels' voidage and the parcels carrying a drag force.
#include "TestFolder.hpp"
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/coupling/CouplingSystem.hpp"
#include "engine/dem/DemSystem.hpp"
#include "engine/graph/Simulation.hpp"
#include "io/CaseMesh.hpp"
#include "io/Config.hpp"

using namespace cgdem;

namespace {
std::filesystem::path writeCase(const std::string& name, const std::string& coupling) {
    const auto folder = cgdem::test::testFolder() / name;
    std::filesystem::create_directories(folder);
    std::ofstream(folder / "case.toml") << "[mesh]\nfile = \"" << CGDEM_SOURCE_DIR << "/cases/demo/demo.geo\"\n"
        << "size = 0.01\nelements = \"hex\"\n\n"
        << "[boundary.inlet]\ntype = \"velocity_inlet\"\nnormal_velocity = 1.2\n\n"
        << "[boundary.outlet]\ntype = \"pressure_outlet\"\n\n[boundary.walls]\ntype = \"wall\"\n\n"
        << "[gas]\ndt = 2e-4\n\n"
        << "[particles]\ndensity = 2523\ndiameter = 0.003\ncount = 400\ncount_of = \"parcels\"\n"
        << "fill = \"box [0.002,0.002,0.002] [0.048,0.048,0.05]\"\nrestitution = 0.9\n\n"
        << "[coupling]\n" << coupling << "\n[time]\nend = 0.01\n";
    return folder;
}
} // namespace

TEST(CouplingScene, NodesFollowTheConfig) {
    auto plain = graph::Scene::fromParams(io::loadConfig(writeCase("plain", "drag = \"gidaspow\"\n")));
    EXPECT_TRUE(plain.has("coupling.voidage") && plain.has("coupling.drag") && plain.has("coupling.exchange"));
    EXPECT_FALSE(plain.has("coupling.smoothing"));
    EXPECT_FALSE(plain.has("coupling.emms"));
    EXPECT_FALSE(plain.has("coupling.gas_velocity")) << "the cell value needs no reconstruction node";
    EXPECT_FALSE(plain.has("coupling.gas_to_parcels")) << "the concurrent scheme hands the DEM the gas of step n";
    auto sequential = graph::Scene::fromParams(io::loadConfig(writeCase("sequential", "drag = \"gidaspow\"\nscheme = \"sequential\"\n")));
    EXPECT_TRUE(sequential.has("coupling.gas_to_parcels"));
    auto full = graph::Scene::fromParams(io::loadConfig(
        writeCase("full", "drag = \"gidaspow\"\ndrag_correction = \"zhang2010\"\nsmoothing = \"cell_clusters\"\ncluster_cells = 8\n"
                          "gas_velocity_at_parcel = \"gradient\"\n")));
    EXPECT_TRUE(full.has("coupling.smoothing") && full.has("coupling.emms") && full.has("coupling.gas_velocity"));
}

TEST(CouplingScene, ShortCoupledRunStaysFiniteAndExchangesMomentum) {
    for (const std::string extra : {"", "voidage = \"divided\"\nsmoothing = \"diffusion\"\nbandwidth = 0.01\n",
                                    "scheme = \"sequential\"\nvoidage_rate = \"solids_flux\"\n",
                                    "gas_velocity_at_parcel = \"gradient\"\ndrag_correction = \"yang2003\"\n"}) {
        const CaseParams params = io::loadConfig(writeCase("run", "drag = \"gidaspow\"\n" + extra));
        graph::Simulation sim(params, io::loadCaseMesh(params));
        sim.run(params.time.end);
        const auto& state = sim.state();
        const auto* coupling = state.find<coupling::CouplingSystem>();
        const auto* dem = state.find<dem::DemSystem>();
        ASSERT_TRUE(coupling && dem);
        double parcelVolume = 0.0, solids = 0.0, upward = 0.0;
        for (double r : dem->parcels.radius) parcelVolume += 4.0 / 3.0 * M_PI * r * r * r;
        for (double s : coupling->solids()) solids += s;
        EXPECT_NEAR(solids, parcelVolume, 1e-10 * parcelVolume) << extra;
        ASSERT_EQ(coupling->dragForce().size(), dem->parcels.size());
        for (const auto& f : coupling->dragForce()) { ASSERT_TRUE(f.allFinite()); upward += f.z(); }
        for (const auto& v : dem->parcels.velocity) ASSERT_TRUE(v.allFinite());
        EXPECT_GT(upward, 0.0);   // the inflow drags the bed upward
        double minEps = 1.0;
        for (double e : coupling->voidage()) minEps = std::min(minEps, e);
        EXPECT_LT(minEps, 0.97);   // the fill holds about 5.6 % solids
        EXPECT_GE(minEps, params.coupling.minVoidage);
        std::printf("%s: %zu parcels, total drag up %.4g N (weight %.4g N), min voidage %.3f\n",
                    extra.empty() ? "defaults" : extra.substr(0, extra.find('\n')).c_str(), dem->parcels.size(), upward,
                    2523 * parcelVolume * 9.81, minEps);
    }
}
