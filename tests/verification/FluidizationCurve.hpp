#pragma once
// A fluidization curve in a small column (Jurtz et al. 2020 Fig. 2 particles): a square
// box column of hexahedra (in memory; default 50 × 50 × 200 mm at 10 mm) with a velocity inlet at the
// bottom (a distributor: solid for parcels), a pressure outlet at the top and walls, filled with coarse-grained parcels of the
// paper's glass; the superficial velocity is stepped through a list of levels (each held for a settling
// time, then ΔP averaged over a window). ΔP is the bed's frictional pressure drop, p_rgh at the
// distributor minus p_rgh at the outlet (the gas's hydrostatic head removed), each extrapolated from the
// adjacent cell layer with the cell pressure gradient. The bed weight per area is buoyancy corrected,
// Σ m (1 − ρ_g/ρ_p) g / A. U_mf is the intersection of the packed-bed branch (a least-squares fit
// ΔP = a U + b U², Ergun's form, through the levels below U_mf) with the plateau mean.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/coupling/CouplingSystem.hpp"
#include "engine/dem/DemSystem.hpp"
#include "engine/gas/GasSolver.hpp"
#include "engine/graph/Simulation.hpp"
#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"
#include "io/Config.hpp"

namespace cgdem::coupling::test {

struct FluidizationSpec {
    std::filesystem::path folder;             // where case.toml is written
    std::string sourceDir;                    // the repository (cases/demo/demo.geo)
    long parcels = 2000;
    double scaleFactor = 3.0;                 // l
    double diameter = 1.52e-3, particleDensity = 2523.0, gasDensity = 1.2, gasViscosity = 1.8e-5;
    double youngsModulus = 5e6, restitution = 0.9, friction = 0.15;
    double gasDt = 5e-4;
    double width = 0.05, height = 0.2, cellSize = 0.01;   // square column [m], hexahedra [m]
    double fillHeight = 0.15;                 // parcels inserted below this height [m]
    double fillTime = 0.3;                    // at the first level, before its settling time [s]
    double settleTime = 0.2, averageTime = 0.3;   // per level [s] (plateauSettle/Average from plateauFrom on)
    double plateauFrom = 1e9, plateauSettleTime = 0.2, plateauAverageTime = 0.3;
    std::vector<double> velocities;           // superficial U per level, in the order run [m/s]
    std::string drag = "gidaspow";
};

struct FluidizationPoint {
    double velocity = 0.0, pressureDrop = 0.0, spread = 0.0;   // U [m/s], mean ΔP [Pa], its std dev [Pa]
    double weightPerArea = 0.0;   // W/A of the parcels in the column at the end of the level [Pa]
    double fluidSupport = 0.0;    // mean Σ (drag + pressure force)_z / Σ m |g|: the share of the weight the gas carries
};

struct FluidizationCurve {
    std::vector<FluidizationPoint> points;
    double bedWeightPerArea = 0.0;            // at the end [Pa]
    double wallSeconds = 0.0;
    long parcels = 0;
};

inline std::filesystem::path writeFluidizationCase(const FluidizationSpec& s) {
    std::filesystem::create_directories(s.folder);
    std::ofstream(s.folder / "case.toml")
        << "[mesh]\nfile = \"" << s.sourceDir << "/cases/demo/demo.geo\"\n\n"   // (the column is built in memory)
        << "[boundary.inlet]\ntype = \"velocity_inlet\"\nnormal_velocity = " << s.velocities.front() << "\n\n"
        << "[boundary.outlet]\ntype = \"pressure_outlet\"\n\n[boundary.walls]\ntype = \"wall\"\n\n"
        << "[gas]\ndensity = " << s.gasDensity << "\nviscosity = " << s.gasViscosity << "\ndt = " << s.gasDt << "\n\n"
        << "[particles]\ndensity = " << s.particleDensity << "\ndiameter = " << s.diameter << "\ncount = " << s.parcels
        << "\ncount_of = \"parcels\"\nfill = \"box [0.001,0.001,0.001] [" << s.width - 0.001 << "," << s.width - 0.001 << "," << s.fillHeight << "]\"\n"
        << "youngs_modulus = " << s.youngsModulus << "\nrestitution = " << s.restitution << "\nfriction = " << s.friction << "\n\n"
        << "[coarse_graining]\nscale_factor = " << s.scaleFactor << "\n\n"
        << "[coupling]\ndrag = \"" << s.drag << "\"\n\n[time]\nend = 100\n\n[output]\nvtk_interval = 0\n";
    return s.folder / "case.toml";
}

inline FluidizationCurve runFluidizationCurve(const FluidizationSpec& spec) {
    const auto start = std::chrono::steady_clock::now();
    const CaseParams params = io::loadConfig(writeFluidizationCase(spec));
    mesh::BoxSpec box;
    box.upper = mesh::Vec3(spec.width, spec.width, spec.height);
    const int across = static_cast<int>(std::lround(spec.width / spec.cellSize));
    box.cells = {across, across, static_cast<int>(std::lround(spec.height / spec.cellSize))};
    box.sideNames = {"walls", "walls", "walls", "walls", "inlet", "outlet"};
    graph::Simulation sim(params, std::make_shared<const mesh::Mesh>(mesh::buildMesh(mesh::makeBoxMesh(box))));
    graph::SimulationState& state = sim.state();
    gas::GasSolver& gas = **state.find<gas::GasSolver*>();
    const dem::DemSystem& dem = *state.find<dem::DemSystem>();
    const CouplingSystem& coupling = *state.find<CouplingSystem>();
    const mesh::Mesh& m = gas.mesh();
    const int inlet = m.findPatch("inlet");
    double zMin = 1e9, zMax = -1e9, cellHeight = 0.0;
    for (mesh::Index c = 0; c < m.nCells(); ++c) { zMin = std::min(zMin, m.cellCentres[c].z()); zMax = std::max(zMax, m.cellCentres[c].z()); }
    cellHeight = 2.0 * zMin;   // hexahedral layers from z = 0
    const double area = spec.width * spec.width;
    // ΔP = p_rgh(z = 0) − p_rgh(z = H) from the bottom and top cell layers.
    const auto pressureDrop = [&] {
        const auto& p = gas.state().pressure;
        const auto& grad = gas.pressureGradient();
        double bottom = 0.0, top = 0.0;
        int nBottom = 0, nTop = 0;
        for (mesh::Index c = 0; c < m.nCells(); ++c) {
            const double z = m.cellCentres[c].z();
            if (z < zMin + 0.25 * cellHeight) { bottom += p[c] - grad(c, 2) * 0.5 * cellHeight; ++nBottom; }
            if (z > zMax - 0.25 * cellHeight) { top += p[c] + grad(c, 2) * 0.5 * cellHeight; ++nTop; }
        }
        return bottom / nBottom - top / nTop;
    };
    const auto weightPerArea = [&] {
        double weight = 0.0;
        for (double mass : dem.parcels.mass) weight += mass;
        return weight * (1.0 - spec.gasDensity / spec.particleDensity) * 9.81 / area;
    };
    FluidizationCurve curve;
    double time = 0.0;
    for (std::size_t level = 0; level < spec.velocities.size(); ++level) {
        const double u = spec.velocities[level];
        const bool plateau = u >= spec.plateauFrom;
        gas.boundary().patches[static_cast<std::size_t>(inlet)].normalSuperficialSpeed = u;
        time += (plateau ? spec.plateauSettleTime : spec.settleTime) + (level == 0 ? spec.fillTime : 0.0);
        sim.run(time);
        const double averageTime = plateau ? spec.plateauAverageTime : spec.averageTime;
        double sum = 0.0, sumSquares = 0.0, support = 0.0;
        long samples = 0;
        sim.run(time + averageTime, [&](const graph::StepContext&) {
            const double dp = pressureDrop();
            sum += dp;
            sumSquares += dp * dp;
            ++samples;
            double lift = 0.0, weight = 0.0;
            const auto& drag = coupling.dragForce();
            const auto& pressure = coupling.pressureForce();
            for (std::size_t i = 0; i < drag.size(); ++i) lift += drag[i].z() + pressure[i].z();
            for (double mass : dem.parcels.mass) weight += mass * 9.81;
            support += lift / weight;
        });
        time += averageTime;
        const double mean = sum / samples;
        curve.points.push_back({spec.velocities[level], mean, std::sqrt(std::max(0.0, sumSquares / samples - mean * mean)), weightPerArea(),
                                support / samples});
    }
    curve.parcels = static_cast<long>(dem.parcels.size());
    curve.bedWeightPerArea = weightPerArea();
    curve.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return curve;
}

struct FluidizationFigures {
    double minimumFluidization = 0.0;    // U_mf from the branch intersection [m/s]
    double plateau = 0.0;                // mean ΔP of the plateau levels [Pa]
    double plateauError = 0.0;           // mean over the plateau levels of ΔP / (W/A) − 1
};

// Packed-bed levels: U < packedBelow; plateau levels: U ≥ plateauFrom.
inline FluidizationFigures analyseFluidizationCurve(const FluidizationCurve& curve, double packedBelow, double plateauFrom) {
    double suu = 0.0, suv = 0.0, svv = 0.0, sup = 0.0, svp = 0.0, plateau = 0.0, ratio = 0.0;
    int nPlateau = 0;
    for (const auto& point : curve.points) {
        const double u = point.velocity, v = u * u;   // ΔP = a u + b u²
        if (u < packedBelow) { suu += u * u; suv += u * v; svv += v * v; sup += u * point.pressureDrop; svp += v * point.pressureDrop; }
        if (u >= plateauFrom) { plateau += point.pressureDrop; ratio += point.pressureDrop / point.weightPerArea; ++nPlateau; }
    }
    FluidizationFigures out;
    out.plateau = plateau / nPlateau;
    const double det = suu * svv - suv * suv;
    const double a = (sup * svv - svp * suv) / det, b = (svp * suu - sup * suv) / det;
    // a U + b U² = plateau
    out.minimumFluidization = std::abs(b) < 1e-12 * std::abs(a) ? out.plateau / a
                                                                 : (-a + std::sqrt(a * a + 4.0 * b * out.plateau)) / (2.0 * b);
    out.plateauError = ratio / nPlateau - 1.0;
    return out;
}

} // namespace cgdem::coupling::test
