// coupling.smoothing (only when coupling.smoothing ≠ "none"): cell-cluster or diffusion smoothing of the
// solids, then ε (clamp) to the gas.
#include "engine/coupling/CouplingSetup.hpp"
#include "engine/graph/Effect.hpp"

namespace cgdem::coupling {
namespace {

std::vector<graph::Task> makeTasks(const CaseParams& params, graph::SimulationState& state) {
    CouplingSystem& coupling = couplingSystemOf(params, state);
    graph::Task task;
    task.name = "coupling.smoothing";
    task.reads = {"coupling.solids"};
    task.writes = {"coupling.voidage"};
    task.body = [&coupling, gas = std::make_shared<GasLink>(state.fields)](const graph::StepContext& context) {
        coupling.smooth();
        coupling.finishVoidage();
        giveVoidageToGas(coupling, *gas, context.step == 0);
    };
    return {task};
}

} // namespace

CGDEM_REGISTER_EFFECT(graph::Effect{"coupling.smoothing", graph::Phase::Couple,
                                    "voidage smoothing: METIS cell clusters (Jurtz) or implicit diffusion (Sun & Xiao)",
                                    [](const CaseParams& p) { return coupled(p) && p.coupling.smoothing != VoidageSmoothing::None; },
                                    makeTasks});

} // namespace cgdem::coupling
