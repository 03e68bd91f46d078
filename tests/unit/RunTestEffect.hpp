#pragma once
// A deterministic stand-in for the gas and DEM subsystems, for tests of what a run writes (probes,
// statistics, checkpoints, studies) without physics: one effect "gas.test" that publishes the fields the
// probes read (cell fields pressure and voidage; parcel positions, diameter, velocity, mass) from a
// chaotic map x <- frac(3.9 x (1 - x) + 0.01 k) per cell and parcel, so any state a restart failed to
// restore changes every later value. Its state is registered as checkpoint section "test.state"; the
// number of steps this process computed is published as summary value "test.steps_in_process" (not
// checkpointed), which tells a restarted run from an uninterrupted one.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/graph/CheckpointStream.hpp"
#include "engine/graph/Effect.hpp"
#include "engine/graph/SimulationState.hpp"

namespace cgdem::runtest {

struct TestSubsystem {
    std::vector<double> cellState, pressure, voidage;
    std::vector<double> positions, diameter, velocity, mass;
    long stepsInProcess = 0;
    double height = 1.0;

    void update() {
        for (std::size_t c = 0; c < cellState.size(); ++c) {
            double& x = cellState[c];
            x = 3.9 * x * (1.0 - x) + 0.01 * static_cast<double>(c % 7);
            x -= std::floor(x);
            voidage[c] = 0.4 + 0.5 * x;
            pressure[c] = 1000.0 * (1.0 - 0.5 * voidage[c]) + 10.0 * x;
        }
        for (std::size_t i = 0; i < diameter.size(); ++i) {
            double& z = positions[3 * i + 2];
            const double x = cellState[i % cellState.size()];
            velocity[3 * i + 2] = (x - 0.5) * 0.2;
            velocity[3 * i] = 0.05 * x;
            z = 0.05 * height + 0.6 * height * x;
        }
        ++stepsInProcess;
    }
};

inline graph::EffectRegistry testRegistry(int parcels = 12) {
    graph::EffectRegistry registry;
    graph::Effect effect;
    effect.name = "gas.test";
    effect.phase = graph::Phase::Advance;
    effect.summary = "deterministic test fields";
    effect.enabled = [](const CaseParams& p) { return p.gas.has_value(); };
    effect.makeTasks = [parcels](const CaseParams&, graph::SimulationState& state) {
        auto& sub = state.emplace<TestSubsystem>();
        const std::size_t cells = static_cast<std::size_t>(state.mesh->nCells());
        double top = 0.0;
        for (const auto& p : state.mesh->points) top = std::max(top, p.z());
        sub.height = top;
        sub.cellState.resize(cells);
        for (std::size_t c = 0; c < cells; ++c) sub.cellState[c] = 0.1 + 0.8 * static_cast<double>(c) / static_cast<double>(cells);
        sub.pressure.assign(cells, 0.0);
        sub.voidage.assign(cells, 1.0);
        const std::size_t n = static_cast<std::size_t>(parcels);
        sub.positions.assign(3 * n, 0.0);
        sub.velocity.assign(3 * n, 0.0);
        sub.diameter.resize(n);
        sub.mass.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            sub.positions[3 * i] = 0.01 + 0.03 * static_cast<double>(i % 4) / 3.0;
            sub.positions[3 * i + 1] = 0.025;
            sub.positions[3 * i + 2] = 0.02;
            sub.diameter[i] = 1e-3 * (1.0 + static_cast<double>(i % 3));
            sub.mass[i] = 2500.0 * 3.14159 / 6.0 * std::pow(sub.diameter[i], 3);
        }
        auto real = [](std::vector<double>& v) { return [&v] { return std::span<const double>(v); }; };
        state.cellFields.push_back({"pressure", 1, real(sub.pressure), {}});
        state.cellFields.push_back({"voidage", 1, real(sub.voidage), {}});
        state.parcelPositions = real(sub.positions);
        state.parcelFields.push_back({"diameter", 1, real(sub.diameter), {}});
        state.parcelFields.push_back({"velocity", 3, real(sub.velocity), {}});
        state.parcelFields.push_back({"mass", 1, real(sub.mass), {}});
        state.summaryValues["test.steps_in_process"] = [&sub] { return static_cast<double>(sub.stepsInProcess); };
        state.checkpointSections.push_back(
            {"test.state",
             [&sub](std::ostream& out) {
                 graph::checkpoint::writeVector(out, sub.cellState);
                 graph::checkpoint::writeVector(out, sub.positions);
                 graph::checkpoint::writeVector(out, sub.velocity);
                 graph::checkpoint::writeVector(out, sub.voidage);
                 graph::checkpoint::writeVector(out, sub.pressure);
             },
             [&sub](std::istream& in) {
                 sub.cellState = graph::checkpoint::readVector<double>(in);
                 sub.positions = graph::checkpoint::readVector<double>(in);
                 sub.velocity = graph::checkpoint::readVector<double>(in);
                 sub.voidage = graph::checkpoint::readVector<double>(in);
                 sub.pressure = graph::checkpoint::readVector<double>(in);
             }});
        graph::Task task;
        task.name = "gas.test";
        task.writes = {"gas.test"};
        task.body = [&sub](const graph::StepContext&) { sub.update(); };
        return std::vector<graph::Task>{task};
    };
    registry.add(effect);
    return registry;
}

// A case on the demo box (cases/demo/demo.geo, 50 x 50 x 200 mm) meshed with 25 mm hexahedra: 2 x 2 x 8
// cells. `extra` is appended to the TOML (e.g. an [output] section).
inline std::filesystem::path writeTestCase(const std::filesystem::path& folder, const std::string& output) {
    std::filesystem::create_directories(folder);
    std::ofstream(folder / "case.toml") << "[mesh]\nfile = \"" << CGDEM_SOURCE_DIR << "/cases/demo/demo.geo\"\n"
        << "size = 0.025\nelements = \"hex\"\n\n"
        << "[boundary.inlet]\ntype = \"velocity_inlet\"\nnormal_velocity = 0.5\n\n"
        << "[boundary.outlet]\ntype = \"pressure_outlet\"\n\n[boundary.walls]\ntype = \"wall\"\n\n"
        << "[gas]\ndt = 0.001\n\n[time]\nend = 0.02\n\n" << output;
    return folder;
}

} // namespace cgdem::runtest

namespace cgdem::runtest {

// A pure DEM case on the same box (the DEM effect of the build, no gas): `parcels` parcels of 4 mm settling.
inline std::filesystem::path writeDemCase(const std::filesystem::path& folder, int parcels, double end,
                                          const std::string& extra = "") {
    std::filesystem::create_directories(folder);
    std::ofstream(folder / "case.toml") << "[mesh]\nfile = \"" << CGDEM_SOURCE_DIR << "/cases/demo/demo.geo\"\n"
        << "size = 0.025\nelements = \"hex\"\n\n"
        << "[boundary.inlet]\ntype = \"wall\"\n\n[boundary.outlet]\ntype = \"wall\"\n\n[boundary.walls]\ntype = \"wall\"\n\n"
        << "[particles]\ndensity = 2500\ndiameter = 0.004\ncount = " << parcels << "\ncount_of = \"parcels\"\n"
        << "fill = \"box [0.005,0.005,0.005] [0.045,0.045,0.06]\"\nrestitution = 0.5\n\n"
        << "[time]\nend = " << end << "\n\n" << extra;
    return folder;
}

} // namespace cgdem::runtest
