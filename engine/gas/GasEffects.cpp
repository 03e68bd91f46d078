// The gas effect of a scene with [gas]: one task in the Advance phase (concurrent with the DEM branch)
// that takes one PISO step of the GasSolver. In a pure-CFD scene the voidage is the prescribed
// [gas] voidage and the exchange fields stay zero; with [particles] the coupling effects provide them
// (written into GasState before the step, read here as previous-step values). A scene that asks for a
// turbulence model gets a second task, gas.turbulence_step, after the PISO step (segregated k and e, whose
// turbulent viscosity the next PISO step reads), its output arrays and its checkpoint section; a laminar
// scene has none of them.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/gas/CourantNumber.hpp"
#include "engine/gas/GasSolver.hpp"
#include "engine/graph/CheckpointStream.hpp"
#include "engine/graph/Effect.hpp"
#include "engine/graph/SimulationState.hpp"
#include "mesh/InputError.hpp"

namespace cgdem::gas {
namespace {
constexpr double kGasSpeedBound = 340.0;   // [m/s], about the speed of sound in air


// What the effect keeps between steps: the solver and run statistics.
struct GasRun {
    GasRun(std::shared_ptr<const mesh::Mesh> mesh, GasSettings settings, GasBoundary boundary, graph::FieldStore& store)
        : solver(std::move(mesh), std::move(settings), std::move(boundary), &store) {}
    GasSolver solver;
    GasStepReport last;
    TurbulenceStepReport lastTurbulence;
    long turbulenceClipped = 0;   // cells where a floor of k or e acted, summed over steps
    double worstImbalance = 0.0;
    long pressureIterations = 0, steps = 0;
    double maxDominance = 1.0;        // of the momentum matrix over the run (GasStepReport)
    CourantMaximum maxCourant;        // cell Courant number over the run, and where
    double maxCourantTime = 0.0;

};

std::vector<graph::Task> makeGasTasks(const CaseParams& params, graph::SimulationState& state) {
    const std::string configName = params.configFile.filename().string();
    GasSettings settings = GasSettings::fromParams(*params.gas, params.gravity, configName, params.particles.has_value());
    // Π scaling of the coarse graining (Jurtz Eq. 1): the parcels' gas has the viscosity l μ.
    if (params.particles && params.coarseGraining.propertyScaling == PropertyScaling::Pi) settings.viscosity *= params.coarseGraining.scaleFactor;
    GasBoundary boundary = GasBoundary::fromParams(*state.mesh, params.boundaries, settings.density, configName);
    // Its fields go into the run's store, where the coupling finds them by name (engine/coupling/GasLink.hpp).
    GasRun& run = state.emplace<GasRun>(state.mesh, settings, std::move(boundary), state.fields);
    // For tests and tools that inspect the solver itself; no effect looks it up (they use its fields).
    state.emplace<GasSolver*>(&run.solver);
    const bool coupled = params.particles.has_value();
    if (!coupled) {
        const double eps = params.gas->voidage;
        run.solver.prescribeVoidage([eps](const Vec3&) { return eps; });
    }
    const GasState& gas = run.solver.state();
    // A step that carries the inflow through more than the cell behind the inlet cannot be right from the
    // first step on: refused at start-up (and by `cgdem check`) unless gas.force_dt.
    const CourantMaximum inlet = maxInletCourantNumber(*state.mesh, run.solver.boundary(), gas.flux, params.gas->dt);
    state.summaryValues["gas.inlet_courant"] = [value = inlet.value] { return value; };
    if (inlet.value > kInletCourantLimit && !params.gas->forceDt)
        throw InputError(fmt::format(
            "{}: gas.dt = {:.4g} s: the inlet Courant number is {:.3g} (superficial inlet speed x dt / the mean cell "
            "size), above {:g}: the inflow crosses a cell in less than one step, and in the bed the gas moves "
            "several times faster; set gas.dt <= {:.3g} s, or gas.force_dt = true to accept it",
            configName, params.gas->dt, inlet.value, kInletCourantLimit,
            params.gas->dt * kInletCourantLimit / inlet.value));
    const long nCells = gas.pressure.size();
    // Output: the gas fields with a VTK name (GasState.cpp) and the static pressure p = p_rgh + rho g . x.
    auto pressureOut = std::make_shared<ScalarField>();
    state.fields.declareDerived(graph::fieldSpec("gas.static_pressure", "gas", graph::Location::Cell, "Pa", "pressure"), 1, [&run, pressureOut] {
        *pressureOut = run.solver.staticPressure();
        return std::span<const double>(pressureOut->data(), static_cast<std::size_t>(pressureOut->size()));
    });
    state.summaryValues["conservation.gas_mass_imbalance_rel"] = [&run] { return run.worstImbalance; };
    state.summaryValues["gas.pressure_iterations_per_step"] = [&run] {
        return run.steps > 0 ? static_cast<double>(run.pressureIterations) / run.steps : 0.0;
    };
    state.summaryValues["gas.max_momentum_dominance"] = [&run] { return run.maxDominance; };
    state.summaryValues["gas.max_courant"] = [&run] { return run.maxCourant.value; };
    state.warnings.push_back([&run, dt = params.gas->dt]() -> std::string {
        if (!(run.maxCourant.value > kCourantWarning)) return {};
        const Vec3& at = run.solver.mesh().cellCentres[run.maxCourant.cell];
        return fmt::format("gas.dt = {:.4g} s: the cell Courant number reached {:.3g} (at t = {:.6g} s in cell {} at "
                           "({:.4g}, {:.4g}, {:.4g}) m), above {:g}, where a bed's answer starts to depend on the "
                           "step; check it with gas.dt = {:.3g} s",
                           dt, run.maxCourant.value, run.maxCourantTime, run.maxCourant.cell, at.x(), at.y(), at.z(),
                           kCourantWarning, dt * kCourantWarning / run.maxCourant.value);
    });
    // The viscosity the gas ran with (l μ under Π scaling).
    state.summaryValues["gas.viscosity_pa_s"] = [&run] { return run.solver.settings().viscosity; };
    state.instabilityCauses.push_back([&run] {
        const GasStepReport& last = run.last;
        if (!(last.momentumDominance > kHighMomentumDominance)) return std::string();
        const Vec3& at = run.solver.mesh().cellCentres[last.dominantCell];
        return fmt::format("the gas crosses cells much thinner than it moves in a step: the momentum diagonal is {:.3g} "
                           "times its time term in cell {} at ({:.4g}, {:.4g}, {:.4g}) m, where PISO's splitting error "
                           "grows; use outer iterations (gas.outer_correctors = 3, gas.velocity_relaxation = 0.7), "
                           "gas.momentum_predictor = \"off\", a smaller [gas] dt, or cells no thinner than u dt",
                           last.momentumDominance, last.dominantCell, at.x(), at.y(), at.z());
    });
    state.summaryValues["gas.max_velocity_m_s"] = [&run] { return run.solver.state().velocity.rowwise().norm().maxCoeff(); };
    state.memory.push_back({"gas", [&run] { return run.solver.memoryBytes(); }});
    // The solver's fields and the run statistics the summary reports (so that a restarted run's summary
    // matches the uninterrupted one).
    state.checkpointSections.push_back(
        {"gas.solver",
         [&run](std::ostream& out) {
             run.solver.saveCheckpoint(out);
             graph::checkpoint::write(out, run.worstImbalance);
             graph::checkpoint::write<std::int64_t>(out, run.pressureIterations);
             graph::checkpoint::write<std::int64_t>(out, run.steps);
             graph::checkpoint::write(out, run.maxDominance);
             graph::checkpoint::write(out, run.maxCourant.value);
             graph::checkpoint::write<std::int64_t>(out, run.maxCourant.cell);
             graph::checkpoint::write(out, run.maxCourantTime);
         },
         [&run](std::istream& in) {
             run.solver.loadCheckpoint(in);
             run.worstImbalance = graph::checkpoint::read<double>(in);
             run.pressureIterations = static_cast<long>(graph::checkpoint::read<std::int64_t>(in));
             run.steps = static_cast<long>(graph::checkpoint::read<std::int64_t>(in));
             run.maxDominance = graph::checkpoint::read<double>(in);
             run.maxCourant.value = graph::checkpoint::read<double>(in);
             run.maxCourant.cell = static_cast<mesh::Index>(graph::checkpoint::read<std::int64_t>(in));
             run.maxCourantTime = graph::checkpoint::read<double>(in);
         }});

    graph::Task step;
    step.name = "gas.piso_step";
    step.writes = {"gas.velocity", "gas.pressure", "gas.flux"};
    if (coupled) step.readsPrevious = {"coupling.voidage", "coupling.exchange_coefficient", "coupling.exchange_source"};
    std::vector<graph::Task> tasks;
    if (run.solver.turbulence()) {
        const TurbulenceFields& turbulence = run.solver.turbulence()->fields();
        state.cellFields.push_back({"k", 1, [&turbulence, nCells] { return std::span<const double>(turbulence.k.data(), nCells); }, {}});
        state.cellFields.push_back({"dissipation", 1,
                                    [&turbulence, nCells] { return std::span<const double>(turbulence.dissipation.data(), nCells); }, {}});
        state.cellFields.push_back({"turbulent_viscosity", 1, [&turbulence, nCells] {
                                        return std::span<const double>(turbulence.turbulentViscosity.data(), nCells);
                                    }, {}});
        state.summaryCounts["gas.turbulence_clipped_cells"] = [&run] { return static_cast<long long>(run.turbulenceClipped); };
        state.summaryValues["gas.max_turbulent_viscosity_ratio"] = [&run] {
            return run.solver.turbulence()->fields().turbulentViscosity.maxCoeff() / run.solver.settings().viscosity;
        };
        state.checkpointSections.push_back({"gas.turbulence",
                                            [&run](std::ostream& out) {
                                                run.solver.turbulence()->saveCheckpoint(out);
                                                graph::checkpoint::write<std::int64_t>(out, run.turbulenceClipped);
                                            },
                                            [&run](std::istream& in) {
                                                run.solver.turbulence()->loadCheckpoint(in);
                                                run.turbulenceClipped = static_cast<long>(graph::checkpoint::read<std::int64_t>(in));
                                            }});
        // The PISO step reads the turbulent viscosity of the previous turbulence step.
        step.readsPrevious.push_back("gas.turbulence");
        graph::Task turbulenceStep;
        turbulenceStep.name = "gas.turbulence_step";
        turbulenceStep.reads = {"gas.velocity", "gas.flux"};
        turbulenceStep.writes = {"gas.turbulence"};
        // It reads the voidage of the step just taken, before the coupling overwrites it.
        if (coupled) turbulenceStep.readsPrevious = {"coupling.voidage"};
        turbulenceStep.body = [&run](const graph::StepContext& context) {
            run.lastTurbulence = run.solver.advanceTurbulence(context.dt);
            run.turbulenceClipped += run.lastTurbulence.clippedK + run.lastTurbulence.clippedDissipation;
            const TurbulenceFields& fields = run.solver.turbulence()->fields();
            if (!fields.k.allFinite() || !fields.dissipation.allFinite())
                throw InstabilityError(fmt::format("gas step {} at t = {:.6g} s: non-finite k or dissipation (check [gas] dt "
                                                   "against the cell size and velocity)", context.step, context.time));
        };
        tasks.push_back(std::move(turbulenceStep));
    }
    step.body = [&run](const graph::StepContext& context) {
        run.last = run.solver.advance(context.dt);
        ++run.steps;
        run.pressureIterations += run.last.pressureIterations;
        run.worstImbalance = std::max(run.worstImbalance, run.last.continuityGlobal);
        run.maxDominance = std::max(run.maxDominance, run.last.momentumDominance);
        const VectorField& u = run.solver.state().velocity;
        if (!u.allFinite())
            throw InstabilityError(fmt::format("gas step {} at t = {:.6g} s: non-finite gas velocity (check [gas] dt against "
                                               "the cell size and velocity)", context.step, context.time));
        // A finite blow-up: beyond the speed of sound the incompressible model does not apply, so a gas
        // this fast has diverged (an inlet jet of a fluidized bed stays well below it).
        Eigen::Index fastest = 0;
        const double fastestSpeed = u.rows() > 0 ? std::sqrt(u.rowwise().squaredNorm().maxCoeff(&fastest)) : 0.0;
        if (fastestSpeed > kGasSpeedBound)
            throw InstabilityError(fmt::format("gas step {} at t = {:.6g} s: gas speed {:.3g} m/s in cell {} exceeds {:g} m/s "
                                               "(check: gas velocity bound; the step diverged — reduce [gas] dt)",
                                               context.step, context.time, fastestSpeed, fastest, kGasSpeedBound));
        const CourantMaximum courant =
            maxCourantNumber(run.solver.mesh(), run.solver.state().flux, run.solver.state().voidage, context.dt);
        if (courant.value > run.maxCourant.value) {
            run.maxCourant = courant;
            run.maxCourantTime = context.time;
        }
    };
    tasks.insert(tasks.begin(), std::move(step));
    return tasks;
}

CGDEM_REGISTER_EFFECT(graph::Effect{
    "gas.piso",
    graph::Phase::Advance,
    "volume-averaged incompressible gas: PISO with Rhie-Chow fluxes, implicit exchange coefficient",
    [](const CaseParams& params) { return params.gas.has_value(); },
    makeGasTasks,
});

} // namespace
} // namespace cgdem::gas
