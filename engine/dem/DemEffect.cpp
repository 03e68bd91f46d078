// The DEM sub-step effect: creates the DEM subsystem in the state (only when [particles] is set) and
// contributes one task per phase, each declaring the fields it reads and writes (phase DemSubstep of
// engine/graph/Effect.hpp):
//   dem.drift (½ kick + drift) → dem.neighbours → dem.pair_contacts → [dem.walls] → [dem.rolling] →
//   dem.gather (with the held fluid force of the previous coupling step) → dem.integrate (½ kick, NaN check).
// dem.walls exists only when the mesh has solid patches, dem.rolling only when a rolling friction (particles or a wall) is > 0.
#include <memory>

#include "engine/dem/DemSetup.hpp"
#include "engine/dem/DemSystem.hpp"
#include "engine/dem/WallContacts.hpp"
#include "engine/graph/Effect.hpp"
#include "engine/graph/SimulationState.hpp"

namespace cgdem::dem {

namespace {

std::vector<graph::Task> makeDemTasks(const CaseParams& params, graph::SimulationState& state) {
    DemSystem& dem = demSystemOf(params, state);
    // Every boundary but a pressure outlet is solid for parcels: walls, and inlets (the distributor plate
    // of a fluidized bed lets gas through, not particles). Parcels leave only through outlets.
    std::vector<std::string> wallPatches;
    if (state.mesh)
        for (const BoundaryParams& b : params.boundaries)
            if (b.type != BoundaryType::PressureOutlet && state.mesh->findPatch(b.name) >= 0) wallPatches.push_back(b.name);
    WallContacts* walls = nullptr;
    if (!wallPatches.empty()) {
        auto surface = std::make_shared<const mesh::WallSurface>(*state.mesh, wallPatches);
        walls = &state.emplace<WallContacts>(dem, std::move(surface));
        state.memory.push_back({"walls", [walls] { return walls->memoryBytes(); }});
    }
    const bool rolling = dem.rollingModel() != nullptr;
    using graph::StepContext;
    std::vector<graph::Task> tasks;
    auto task = [&](std::string name, std::vector<std::string> reads, std::vector<std::string> previous,
                    std::vector<std::string> writes, std::function<void(const StepContext&)> body) {
        graph::Task t;
        t.name = std::move(name);
        t.reads = std::move(reads);
        t.readsPrevious = std::move(previous);
        t.writes = std::move(writes);
        t.body = std::move(body);
        tasks.push_back(std::move(t));
    };
    task("dem.drift", {}, {"dem.force", "dem.velocity"}, {"dem.position"},
         [&dem](const StepContext& c) { dem.drift(c.dt); });
    // Sequential coupling (coupling.sequential): the sub-steps wait for the gas step and its velocity at the parcels.
    tasks.back().optionalReads = {"coupling.gas_at_parcels"};
    // The rebuild may sort the parcels: every parcel column is reordered (dem.parcel_order), so a sub-step task
    // of another effect that indexes parcel columns reads dem.parcel_order to run after it. In the outer graph
    // dem.locate removes parcels (every column compacts): an outer task that indexes parcel columns reads
    // dem.cells, which dem.locate writes after the removal.
    task("dem.neighbours", {"dem.position"}, {}, {"dem.neighbours", "dem.parcel_order"},
         [&dem](const StepContext&) { dem.updateNeighbours(); });
    task("dem.pair_contacts", {"dem.neighbours"}, {}, {"dem.pair_contacts"},
         [&dem](const StepContext& c) { dem.computePairContacts(c.dt); });
    std::vector<std::string> gathered{"dem.pair_contacts"};
    if (walls) {
        // After the neighbour update: a spatial sort reorders the wall slots.
        task("dem.walls", {"dem.neighbours"}, {}, {"dem.walls"}, [walls](const StepContext& c) { walls->compute(c.dt); });
        gathered.push_back("dem.walls");
    }
    if (rolling) {
        task("dem.rolling", {"dem.pair_contacts"}, {}, {"dem.rolling"},
             [&dem](const StepContext& c) { dem.computeRolling(c.dt); });
        gathered.push_back("dem.rolling");
    }
    task("dem.gather", gathered, {}, {"dem.force"}, [&dem](const StepContext&) { dem.gather(); });
    tasks.back().optionalReadsPrevious = {"coupling.fluid_force"};   // the gas's forces, in a coupled scene
    task("dem.integrate", {"dem.force"}, {}, {"dem.velocity"},
         [&dem](const StepContext& c) { dem.finish(c.dt, c.step); });
    return tasks;
}

} // namespace

CGDEM_REGISTER_EFFECT(graph::Effect{
    "dem", graph::Phase::DemSubstep,
    "soft-sphere DEM of coarse-grained parcels: Verlet list, pair and wall contacts, velocity Verlet",
    [](const CaseParams& p) { return p.particles.has_value(); }, makeDemTasks});

} // namespace cgdem::dem
