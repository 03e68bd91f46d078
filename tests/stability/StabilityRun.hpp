#pragma once
// Runs a hard case (a run that must stay stable) in process, the way `cgdem run` does, and watches it after
// every coupling step: every published cell and parcel value finite, the voidage the gas sees inside
// [min_voidage, 1], the largest parcel speed and kinetic energy, and at the end the parcel balance and the
// worst per-step gas continuity error. The test then states what its case must satisfy.
#include "TestFolder.hpp"
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include "engine/graph/Simulation.hpp"
#include "io/CaseMesh.hpp"
#include "io/Config.hpp"
#include "mesh/InputError.hpp"

namespace cgdem::stability {

namespace fs = std::filesystem;

// A W x W x H box, x, y in [0, W], z in [0, H]: inlet at z = 0, outlet at z = H, walls around. Cell size and
// element kind come from [mesh] size / elements (the ONELAB parameters of cases/README.md).
inline std::string boxGeo(double width, double height) {
    return "SetFactory(\"Built-in\");\n"
           "size = DefineNumber[ 0.005, Name \"Parameters/size\" ];\n"
           "hexahedra = DefineNumber[ 1, Name \"Parameters/hexahedra\", Choices{0, 1} ];\n"
           "width = " + std::to_string(width) + ";\nheight = " + std::to_string(height) + ";\n"
           "nWidth = Round(width / size);\nnHeight = Round(height / size);\n"
           "If (nWidth < 1)\n  nWidth = 1;\nEndIf\nIf (nHeight < 1)\n  nHeight = 1;\nEndIf\n"
           "Point(1) = {0, 0, 0, size};\n"
           "If (hexahedra)\n"
           "  edge[] = Extrude{width, 0, 0}{ Point{1}; Layers{nWidth}; };\n"
           "  base[] = Extrude{0, width, 0}{ Line{edge[1]}; Layers{nWidth}; Recombine; };\n"
           "  column[] = Extrude{0, 0, height}{ Surface{base[1]}; Layers{nHeight}; Recombine; };\n"
           "Else\n"
           "  Mesh.MeshSizeMax = size;\n  Mesh.MeshSizeMin = size;\n"
           "  edge[] = Extrude{width, 0, 0}{ Point{1}; };\n"
           "  base[] = Extrude{0, width, 0}{ Line{edge[1]}; };\n"
           "  column[] = Extrude{0, 0, height}{ Surface{base[1]}; };\n"
           "EndIf\n"
           "Physical Surface(\"inlet\") = {base[1]};\nPhysical Surface(\"outlet\") = {column[0]};\n"
           "Physical Surface(\"walls\") = {column[2], column[3], column[4], column[5]};\n"
           "Physical Volume(\"bed\") = {column[1]};\n";
}

// Writes cgdem::test::testFolder()/<name>/case.toml (and box.geo) and returns the folder.
inline fs::path writeCase(const std::string& name, const std::string& toml, double width = 0.04, double height = 0.1) {
    const fs::path dir = cgdem::test::testFolder() / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "box.geo") << boxGeo(width, height);
    std::ofstream(dir / "case.toml") << toml;
    return dir;
}

struct Watch {
    long steps = 0;
    long cells = 0;
    std::string nonFinite;                 // "<field> at t = ..." of the first non-finite value, empty if none
    double minVoidage = std::numeric_limits<double>::infinity();
    double maxVoidage = -std::numeric_limits<double>::infinity();
    double maxParcelSpeed = 0.0;           // [m/s] over all steps
    double maxKineticEnergy = 0.0;         // [J] over all steps
    double initialMass = 0.0;              // [kg] of the parcels after insertion
    long long parcels = 0, inserted = 0, exited = 0, lost = 0;   // at the end
    double gasImbalance = 0.0;             // worst per-step relative continuity error (0 without gas)
    double dtGas = 0.0;                    // coupling step [s]
    std::string refusal;                   // the InputError / InstabilityError message, empty if it ran
};

inline double summaryValue(const graph::SimulationState& state, const std::string& key, double fallback = 0.0) {
    const auto it = state.summaryValues.find(key);
    return it == state.summaryValues.end() ? fallback : it->second();
}
inline long long summaryCount(const graph::SimulationState& state, const std::string& key) {
    const auto it = state.summaryCounts.find(key);
    return it == state.summaryCounts.end() ? 0 : it->second();
}

inline void inspect(const graph::SimulationState& state, Watch& w) {
    auto finite = [&](const std::string& what, std::span<const double> values) {
        if (!w.nonFinite.empty()) return;
        for (double v : values)
            if (!std::isfinite(v)) {
                w.nonFinite = what + " at t = " + std::to_string(state.time) + " s";
                return;
            }
    };
    for (const auto& f : state.cellFields)
        if (f.real) {
            const auto values = f.real();
            finite("cell field " + f.name, values);
            if (f.name == "voidage")
                for (double e : values) { w.minVoidage = std::min(w.minVoidage, e); w.maxVoidage = std::max(w.maxVoidage, e); }
        }
    for (const auto& f : state.parcelFields)
        if (f.real) {
            const auto values = f.real();
            finite("parcel field " + f.name, values);
            if (f.name == "velocity")
                for (std::size_t i = 0; i + 2 < values.size(); i += 3)
                    w.maxParcelSpeed = std::max(w.maxParcelSpeed, std::hypot(values[i], values[i + 1], values[i + 2]));
        }
    if (state.parcelPositions) finite("parcel positions", state.parcelPositions());
    w.maxKineticEnergy = std::max(w.maxKineticEnergy, summaryValue(state, "dem.kinetic_energy_j"));
}

inline double parcelMass(const graph::SimulationState& state) {
    double mass = 0.0;
    for (const auto& f : state.parcelFields)
        if (f.name == "mass" && f.real)
            for (double m : f.real()) mass += m;
    return mass;
}

// Called with the state after insertion (t = 0) and after every coupling step, after the common checks:
// what a test measures of its own case.
using Observer = std::function<void(const graph::SimulationState&)>;

// Loads `caseOrToml` (a case folder or its .toml, e.g. one of cases/) with `overrides` and runs it to
// [time] end; `label` names it in the printed line. A refusal (bad input or a detected instability) is
// recorded, not thrown.
inline Watch runCase(const fs::path& caseOrToml, const std::string& label, const std::vector<std::string>& overrides = {},
                     const Observer& observe = {}) {
    Watch w;
    try {
        const CaseParams params = io::loadConfig(caseOrToml, overrides);
        graph::Simulation simulation(params, io::loadCaseMesh(params));
        const auto& state = simulation.state();
        w.cells = state.mesh->nCells();
        w.dtGas = params.gas ? simulation.stepping().couplingDt : 0.0;
        w.initialMass = parcelMass(state);
        inspect(state, w);
        if (observe) observe(state);
        simulation.run(params.time.end, [&](const graph::StepContext&) {
            inspect(state, w);
            if (observe) observe(state);
        });
        w.steps = state.step;
        w.parcels = summaryCount(state, "parcels");
        w.inserted = summaryCount(state, "conservation.parcels_inserted");
        w.exited = summaryCount(state, "conservation.parcels_exited");
        w.lost = summaryCount(state, "conservation.parcels_lost");
        w.gasImbalance = summaryValue(state, "conservation.gas_mass_imbalance_rel");
    } catch (const std::exception& error) {
        w.refusal = error.what();
    }
    std::printf("[%s] cells %ld, steps %ld, eps [%.4g, %.4g], max |v| %.3g m/s, max KE %.3g J, mass %.3g kg, "
                "parcels %lld = %lld inserted - %lld exited - %lld lost, gas imbalance %.3g%s%s\n",
                label.c_str(), w.cells, w.steps, w.minVoidage, w.maxVoidage, w.maxParcelSpeed, w.maxKineticEnergy,
                w.initialMass, w.parcels, w.inserted, w.exited, w.lost, w.gasImbalance,
                w.refusal.empty() ? "" : ", refused: ", w.refusal.c_str());
    return w;
}

// Loads and runs cgdem::test::testFolder()/<name>/case.toml (writeCase) to [time] end.
inline Watch run(const fs::path& dir, const std::vector<std::string>& overrides = {}, const Observer& observe = {}) {
    return runCase(dir / "case.toml", dir.filename().string(), overrides, observe);
}

// The common assertions of the hard cases. Kinetic energy can only come from gravity (a drop of at most the
// column height) and from the gas (drag cannot push a parcel past the interstitial gas speed), so every
// parcel speed stays below `speedBound` and the kinetic energy below 1/2 M speedBound^2.
inline void expectStable(const Watch& w, double minVoidage, double speedBound, double gasImbalanceBound = 1e-8) {
    ASSERT_EQ(w.refusal, "") << "the case ran to its end";
    EXPECT_EQ(w.nonFinite, "") << "no NaN/Inf in any published field";
    if (std::isfinite(w.minVoidage)) {
        EXPECT_GE(w.minVoidage, minVoidage - 1e-12);
        EXPECT_LE(w.maxVoidage, 1.0 + 1e-12);
    }
    EXPECT_EQ(w.lost, 0) << "no parcel leaves through a wall";
    EXPECT_EQ(w.inserted - w.exited - w.lost, w.parcels) << "parcel balance";
    EXPECT_LE(w.maxParcelSpeed, speedBound);
    EXPECT_LE(w.maxKineticEnergy, 0.5 * w.initialMass * speedBound * speedBound);
    EXPECT_LE(w.gasImbalance, gasImbalanceBound) << "gas continuity per step";
}

} // namespace cgdem::stability
