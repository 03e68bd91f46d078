// coupling.energy_budget: the parcels' mechanical energy against the energy the gas brings in through the boundary
// (EnergyBudget.hpp), once per coupling step; a run whose exchange makes energy stops with exit code 2.
// The budget starts with the process, so a restarted run checks its own part.
#include <algorithm>
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "engine/coupling/CouplingSetup.hpp"
#include "engine/coupling/EnergyBudget.hpp"
#include "engine/dem/DemSetup.hpp"
#include "engine/graph/Effect.hpp"
#include "mesh/InputError.hpp"

namespace cgdem::coupling {
namespace {

std::vector<graph::Task> makeTasks(const CaseParams& params, graph::SimulationState& state) {
    dem::DemSystem& dem = dem::demSystemOf(params, state);
    const mesh::Vec3 gravity = dem.settings().gravity;
    // Margin: a tenth of the parcels' weight times the domain's extent along gravity.
    double weight = 0.0;
    for (double m : dem.parcels.mass) weight += m * gravity.norm();
    // The datum of the potential energy: the mesh point farthest along gravity (the lowest one).
    double extent = 0.0;
    mesh::Vec3 datum = state.mesh->points.empty() ? mesh::Vec3::Zero() : state.mesh->points.front();
    if (gravity.norm() > 0.0 && !state.mesh->points.empty()) {
        const mesh::Vec3 down = gravity.normalized();
        double lo = down.dot(datum), hi = lo;
        for (const mesh::Vec3& p : state.mesh->points) {
            lo = std::min(lo, down.dot(p));
            if (down.dot(p) > hi) { hi = down.dot(p); datum = p; }
        }
        extent = hi - lo;
    }
    auto budget = std::make_shared<EnergyBudget>(0.1 * weight * extent + 0.1 * dem.kineticEnergy() + 1e-12);
    graph::Task task;
    task.name = "coupling.energy_budget";
    task.reads = {"dem.cells", "gas.pressure", "gas.velocity", "gas.flux"};
    task.writes = {"coupling.energy_budget"};
    task.body = [&dem, &state, budget, gravity, datum, gas = std::make_shared<GasLink>(state.fields),
                  density = params.gas->density](const graph::StepContext& context) {
        const double power = boundaryPower(*state.mesh, gas->pressure->get(), gas->velocity->get(), gas->flux->values(), density);
        const std::string failed = budget->account(parcelMechanicalEnergy(dem.parcels, gravity, datum), power, context.dt);
        if (!failed.empty())
            throw InstabilityError(fmt::format("coupling step {} at t = {:.6g} s: {}", context.step, context.time, failed));
    };
    return {task};
}

} // namespace

CGDEM_REGISTER_EFFECT(graph::Effect{"coupling.energy_budget", graph::Phase::Couple,
                                    "health: the parcels' kinetic + potential energy against the gas's boundary energy inflow",
                                    coupled, makeTasks});

} // namespace cgdem::coupling
