// Gas continuity in coupled runs (continuity per step ≤ 1e-8 relative, with the
// voidage the coupling delivers): parcels falling in a box closed at the bottom (no net boundary flux:
// the gas only fills the volume the parcels leave, through the outlet) and parcels in an inflow, with
// either voidage rate. The worst step's |Σ cell imbalance| relative to the volume flow the step moves
// (boundary flux plus the displaced volume V |dε/dt|) is what summary.json reports as
// conservation.gas_mass_imbalance_rel. And the drag momentum the gas is charged against what the parcels
// receive, for the concurrent and the sequential coupling scheme.
#include "TestFolder.hpp"
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <tuple>

#include "engine/graph/Simulation.hpp"
#include "io/CaseMesh.hpp"
#include "io/Config.hpp"

using namespace cgdem;

namespace {
std::filesystem::path writeCase(const std::string& name, const std::string& inlet, const std::string& coupling) {
    const auto folder = cgdem::test::testFolder() / name;
    std::filesystem::create_directories(folder);
    std::ofstream(folder / "case.toml") << "[mesh]\nfile = \"" << CGDEM_SOURCE_DIR << "/cases/demo/demo.geo\"\n"
        << "size = 0.01\nelements = \"hex\"\n\n"
        << "[boundary.inlet]\n" << inlet << "\n"
        << "[boundary.outlet]\ntype = \"pressure_outlet\"\n\n[boundary.walls]\ntype = \"wall\"\n\n"
        << "[gas]\ndt = 5e-4\n\n"
        << "[particles]\ndensity = 2523\ndiameter = 0.003\ncount = 600\ncount_of = \"parcels\"\n"
        << "fill = \"box [0.002,0.002,0.002] [0.048,0.048,0.06]\"\nrestitution = 0.9\nyoungs_modulus = 1e6\n\n"
        << "[coupling]\ndrag = \"gidaspow\"\n" << coupling << "\n[time]\nend = 0.03\n";
    return folder;
}
} // namespace

TEST(CouplingContinuity, PerStepRelativeImbalanceOfCoupledRuns) {
    // Both voidage rates: the change of the positions' voidage and the divergence of the parcels' volume
    // flux (engine/coupling/SolidsFluxRate.hpp); the gas must satisfy either exactly.
    for (const auto& [name, inlet, rate] :
         {std::tuple<std::string, std::string, std::string>{"closed", "type = \"wall\"\n", "positions"},
          {"inflow", "type = \"velocity_inlet\"\nnormal_velocity = 1.0\n", "positions"},
          {"closed_flux", "type = \"wall\"\n", "solids_flux"},
          {"inflow_flux", "type = \"velocity_inlet\"\nnormal_velocity = 1.0\n", "solids_flux"}}) {
        const CaseParams params = io::loadConfig(writeCase(name, inlet, "voidage_rate = \"" + rate + "\"\n") / "case.toml");
        graph::Simulation sim(params, io::loadCaseMesh(params));
        sim.run(params.time.end);
        const double worst = sim.state().summaryValues.at("conservation.gas_mass_imbalance_rel")();
        std::printf("%s bottom: worst per-step relative continuity error %.3g over %ld steps\n", name.c_str(), worst,
                    static_cast<long>(sim.state().step));
        EXPECT_LE(worst, 1e-8) << name;
    }
}

TEST(CouplingContinuity, SequentialSchemeChargesTheGasWhatTheParcelsReceive) {
    // The run's drag momentum bookkeeping (summary coupling.drag_momentum_mismatch: |charged to the gas +
    // received by the parcels| over Σ |predicted impulse|) in a fluidized fine powder: 2 000 parcels of a
    // 64 µm FCC at l = 50 in 0.05 m/s, 0.2 s. Concurrently the gas is charged the drag linearised about
    // u^n and the parcels integrate it at u^n, so they differ by K (u^{n+1} − u^n) each step; sequentially,
    // with the partial-elimination coefficient K / (1 + K Δt / m), the parcels see u^{n+1} and receive what
    // the gas gave, up to their sub-steps' departure from the single-step prediction.
    double mismatch[2] = {0.0, 0.0};
    const char* schemes[2] = {"concurrent", "sequential"};
    for (int s = 0; s < 2; ++s) {
        const auto folder = cgdem::test::testFolder() / (std::string("scheme_") + schemes[s]);
        std::filesystem::create_directories(folder);
        std::ofstream(folder / "case.toml")
            << "[mesh]\nfile = \"" << CGDEM_SOURCE_DIR << "/cases/demo/demo.geo\"\nsize = 0.01\nelements = \"hex\"\n\n"
            << "[boundary.inlet]\ntype = \"velocity_inlet\"\nnormal_velocity = 0.05\n\n"
            << "[boundary.outlet]\ntype = \"pressure_outlet\"\n\n[boundary.walls]\ntype = \"wall\"\n\n[gas]\ndt = 5e-4\n\n"
            << "[particles]\ndensity = 1200\ndiameter = 64e-6\ncount = 2000\ncount_of = \"parcels\"\n"
            << "fill = \"box [0.002,0.002,0.002] [0.048,0.048,0.06]\"\nrestitution = 0.5\nyoungs_modulus = 1e6\n\n"
            << "[coarse_graining]\nscale_factor = 50\ncontact_scaling = \"l2\"\n\n"
            << "[coupling]\ndrag = \"gidaspow\"\nscheme = \"" << schemes[s] << "\"\n\n[time]\nend = 0.2\n";
        const CaseParams params = io::loadConfig(folder / "case.toml");
        graph::Simulation sim(params, io::loadCaseMesh(params));
        sim.run(params.time.end);
        mismatch[s] = sim.state().summaryValues.at("coupling.drag_momentum_mismatch")();
    }
    std::printf("drag momentum mismatch: concurrent %.3g, sequential %.3g\n", mismatch[0], mismatch[1]);
    EXPECT_GT(mismatch[0], 1e-3);
    EXPECT_LT(mismatch[1], 0.1 * mismatch[0]);
}
