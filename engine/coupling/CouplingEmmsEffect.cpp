// coupling.emms (only when coupling.drag_correction ≠ "none"): the EMMS heterogeneity index H_d per parcel
// from the cell voidage and the interstitial slip Reynolds number.
#include "engine/coupling/CouplingSetup.hpp"
#include "engine/dem/DemSetup.hpp"
#include "engine/graph/Effect.hpp"

namespace cgdem::coupling {
namespace {

std::vector<graph::Task> makeTasks(const CaseParams& params, graph::SimulationState& state) {
    CouplingSystem& coupling = couplingSystemOf(params, state);
    dem::DemSystem& dem = dem::demSystemOf(params, state);
    // The H_d the run actually uses, tabulated over voidage and Reynolds number, for the output folder.
    if (const EmmsCorrection* emms = coupling.emms())
        state.outputFiles["emms_table.csv"] = [emms] { return correctionTableCsv(*emms); };
    graph::Task task;
    task.name = "coupling.emms";
    task.reads = {"coupling.voidage", "gas.velocity", "dem.cells"};
    task.writes = {"coupling.drag_correction"};
    task.optionalReads = {"coupling.parcel_gas_velocity"};   // coupling.gas_velocity, when the scene has it
    task.body = [&coupling, &dem, gas = std::make_shared<GasLink>(state.fields)](const graph::StepContext&) {
        coupling.correct(dem.parcels, gas->fields());
    };
    return {task};
}

} // namespace

CGDEM_REGISTER_EFFECT(graph::Effect{"coupling.emms", graph::Phase::Couple,
                                    "EMMS drag correction H_d(eps, Re) (yang2003, zhang2010 or a table)",
                                    [](const CaseParams& p) { return coupled(p) && p.coupling.dragCorrection.has_value(); },
                                    makeTasks});

} // namespace cgdem::coupling
