#pragma once
// One run of a scene: the state, the step graph built once, and the time loop. Writers (VTK, probes,
// summary) attach through callbacks and the state's published fields; the simulation knows no file format.
#include <functional>
#include <memory>

#include "engine/graph/Scene.hpp"

namespace cgdem::graph {

struct TimeStepping {
    double couplingDt = 0.0;   // one outer step [s]: the gas step, or for pure DEM a whole number of DEM steps
    double demDt = 0.0;        // [s], 0 without parcels
    int demSubsteps = 0;       // DEM steps per coupling step
};

// Without gas the outer step only paces output and progress: the end time cut into whole steps of at most
// this length [s], each a whole number of DEM steps (the DEM step shortened, never lengthened, to fit).
inline constexpr double kPureDemCouplingStep = 1e-3;

TimeStepping chooseTimeStepping(const CaseParams& params, std::optional<double> demDt);

class Simulation {
public:
    Simulation(const CaseParams& params, std::shared_ptr<const mesh::Mesh> mesh,
               const EffectRegistry& registry = EffectRegistry::instance());
    const Scene& scene() const { return scene_; }
    const StepGraph& graph() const { return graph_; }
    StepGraph& graph() { return graph_; }
    SimulationState& state() { return state_; }
    const SimulationState& state() const { return state_; }
    const TimeStepping& stepping() const { return stepping_; }
    // Advances to `endTime`; `afterStep` runs after every coupling step (output, progress, health).
    void run(double endTime, const std::function<void(const StepContext&)>& afterStep = {});
    long demSteps() const { return state_.step * stepping_.demSubsteps; }

private:
    const CaseParams& params_;
    Scene scene_;
    SimulationState state_;
    StepGraph graph_;
    TimeStepping stepping_;
};

} // namespace cgdem::graph
