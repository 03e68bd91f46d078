// coupling.exchange: per-cell K_k and explicit source for the gas's next step (semi-implicit drag), and the
// fluid forces the DEM integrates in its next sub-steps (pressure force held, drag implicit per sub-step).
#include "engine/coupling/CouplingSetup.hpp"
#include "engine/dem/DemSetup.hpp"
#include "engine/graph/Effect.hpp"

namespace cgdem::coupling {
namespace {

std::vector<graph::Task> makeTasks(const CaseParams& params, graph::SimulationState& state) {
    CouplingSystem& coupling = couplingSystemOf(params, state);
    dem::DemSystem& dem = dem::demSystemOf(params, state);
    graph::Task task;
    task.name = "coupling.exchange";
    task.reads = {"coupling.parcel_drag"};
    task.writes = {"coupling.exchange_coefficient", "coupling.exchange_source", "coupling.fluid_force"};
    task.body = [&coupling, &dem, gas = std::make_shared<GasLink>(state.fields)](const graph::StepContext& context) {
        coupling.exchange(dem.parcels.size(), dem.parcels.cell, &dem.fluid, &gas->velocity->get(), context.dt);
        graph::CellScalars& coefficient = gas->exchangeCoefficient->get();
        graph::CellVectors& source = gas->exchangeSource->get();
        const auto& k = coupling.exchangeCoefficient();
        const auto& s = coupling.exchangeSource();
        for (std::size_t c = 0; c < k.size(); ++c) {
            coefficient[static_cast<long>(c)] = k[c];
            source.row(static_cast<long>(c)) = s[c].transpose();
        }
        const CouplingSystem::ParcelFluidForces f = coupling.parcelFluidForces();
        dem.setFluidForces(f.pressureForce, f.coefficient, f.gasVelocity, f.predictedDrag, dem.parcels.cell, context.dt);
    };
    return {task};
}

} // namespace

CGDEM_REGISTER_EFFECT(graph::Effect{"coupling.exchange", graph::Phase::Couple,
                                    "cell exchange coefficient and source for the gas, held fluid force for the DEM",
                                    coupled, makeTasks});

} // namespace cgdem::coupling
