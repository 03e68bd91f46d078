// coupling.voidage: after dem.locate, the parcels' volume per cell (centroid or divided, excess spread to
// neighbours). Without smoothing it also finishes ε (clamp) and hands it to the gas; with smoothing it
// writes the raw solids that coupling.smoothing reads.
#include "engine/coupling/CouplingSetup.hpp"
#include "engine/dem/DemSetup.hpp"
#include "engine/graph/Effect.hpp"

namespace cgdem::coupling {
namespace {

std::vector<graph::Task> makeTasks(const CaseParams& params, graph::SimulationState& state) {
    CouplingSystem& coupling = couplingSystemOf(params, state);
    dem::DemSystem& dem = dem::demSystemOf(params, state);
    const bool smoothed = coupling.settings().smoothing != Smoothing::None;
    graph::Task task;
    task.name = "coupling.voidage";
    task.reads = {"dem.cells"};
    task.writes = {smoothed ? "coupling.solids" : "coupling.voidage"};
    task.body = [&coupling, &dem, gas = std::make_shared<GasLink>(state.fields), smoothed](const graph::StepContext& context) {
        coupling.mapVoidage(dem.parcels);
        if (smoothed) return;
        coupling.finishVoidage();
        giveVoidageToGas(coupling, *gas, context.step == 0);
    };
    return {task};
}

} // namespace

CGDEM_REGISTER_EFFECT(graph::Effect{"coupling.voidage", graph::Phase::Couple,
                                    "parcel volume to cell voidage (centroid or divided, 29 satellites), clamped at min_voidage",
                                    coupled, makeTasks});

} // namespace cgdem::coupling
