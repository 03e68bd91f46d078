// Hard case "pure gas on a mesh with skewed faces": air at 0.107 m/s through the semi-circular column of
// cases/psri_semicircular (its own psri.geo) at 30 mm cells, 5 000 cells, no parcels. The quad-meshed
// section has hexahedra whose face centres lie off the line between the cell centres, so the Rhie–Chow
// face velocity carries the skewness correction s_f·∇u_f (GasPressure.cpp). Until the old face velocity
// of ddtCorr carried it as well, each step added the new correction on top of the old one held in the
// old flux, and this column diverged from plug flow within 400 steps at any time step (max |u − U| 11 m/s
// at 0.02 s with dt = 50 µs, 340 m/s by 0.1 s; the coupled psri runs on this mesh inherited it as a
// freeboard of swirling gas). Plug flow entering a duct must stay plug flow outside thin wall layers:
// after 400 steps of 50 µs the layers are √(ν t) ≈ 0.6 mm thick, far inside the first 30 mm cell, so the
// whole field stays within a tenth of U of the plug (measured 2.9e-4 m/s). Euler and BDF2 (the old-old
// face velocity has its own skewness part), and both velocity updates (face_flux is the coupled default).
#include "TestFolder.hpp"
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>

#include <tbb/global_control.h>

#include "StabilityRun.hpp"

using namespace cgdem;

namespace {

namespace fs = std::filesystem;

constexpr double kInflow = 0.107;   // [m/s] the psri case's superficial velocity

fs::path writeColumn(const std::string& name, const std::string& gasKeys) {
    const fs::path dir = cgdem::test::testFolder() / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::copy_file(fs::path(CGDEM_SOURCE_DIR) / "cases" / "psri_semicircular" / "psri.geo", dir / "psri.geo");
    std::ofstream(dir / "case.toml") << "[mesh]\nfile = \"psri.geo\"\nsize = 0.03\n"
                                        "[boundary.inlet]\ntype = \"velocity_inlet\"\nnormal_velocity = "
                                     << kInflow
                                     << "\n[boundary.outlet]\ntype = \"pressure_outlet\"\n"
                                        "[boundary.walls]\ntype = \"wall\"\n"
                                        "[gas]\ndensity = 1.184\nviscosity = 1.855e-5\ndt = 5e-5\n"
                                        "pressure_tolerance = 1e-8\n"
                                     << gasKeys << "[time]\nend = 0.02\n[output]\nvtk_interval = 0\n";
    return dir;
}

// The largest departure from plug flow over the steps after the start from rest [m/s].
double maxDeparture(const std::string& name, const std::string& gasKeys) {
    tbb::global_control oneThread(tbb::global_control::max_allowed_parallelism, 1);
    double worst = 0.0;
    const auto w = stability::run(writeColumn(name, gasKeys), {}, [&](const graph::SimulationState& s) {
        if (s.step == 0) return;   // the gas starts at rest
        for (const auto& f : s.cellFields) {
            if (f.name != "gas_velocity" || !f.real) continue;
            const std::span<const double> u = f.real();
            for (std::size_t i = 0; i + 2 < u.size(); i += 3)
                worst = std::max(worst, std::hypot(u[i], u[i + 1], u[i + 2] - kInflow));
        }
    });
    EXPECT_EQ(w.refusal, "");
    EXPECT_EQ(w.nonFinite, "");
    EXPECT_EQ(w.steps, 400);
    std::printf("[%s] max |u - U z| over 400 steps: %.3g m/s\n", name.c_str(), worst);
    return worst;
}

} // namespace

TEST(GasSkewedColumn, PlugFlowStaysPlugWithEulerAndCellGradient) {
    EXPECT_LT(maxDeparture("skewed_column_euler", "velocity_update = \"cell_gradient\"\n"), 0.1 * kInflow);
}

TEST(GasSkewedColumn, PlugFlowStaysPlugWithBdf2) {
    EXPECT_LT(maxDeparture("skewed_column_bdf2", "velocity_update = \"cell_gradient\"\ntime_scheme = \"bdf2\"\n"),
              0.1 * kInflow);
}

TEST(GasSkewedColumn, PlugFlowStaysPlugWithFaceFluxVelocity) {
    EXPECT_LT(maxDeparture("skewed_column_face_flux", "velocity_update = \"face_flux\"\n"), 0.1 * kInflow);
}
