#pragma once
// The scene: which effects a case calls for, and the step graph built from them. The DEM sub-step effects
// form an inner graph run k times by one outer node ("dem.substeps"), which the outer graph runs
// concurrently with the gas branch; coupling and output tasks follow from their declared fields.
#include <memory>
#include <string>
#include <vector>

#include "engine/graph/Effect.hpp"
#include "engine/graph/SimulationState.hpp"
#include "engine/graph/TaskGraph.hpp"

namespace cgdem::graph {

struct Scene {
    std::vector<const Effect*> effects;   // enabled effects, in registry (name) order
    static Scene fromParams(const CaseParams& params, const EffectRegistry& registry = EffectRegistry::instance());
    bool has(const std::string& effectName) const;
};

struct TaskTime {
    std::string name;
    std::string phase;
    double seconds = 0.0;
    long runs = 0;
};

class StepGraph {
public:
    // Builds the inner DEM graph and the outer step graph. Fields in `inputs` exist before the first step.
    // Throws std::invalid_argument on a field without producer, two writers or a cycle.
    static StepGraph build(const Scene& scene, const CaseParams& params, SimulationState& state,
                           const std::vector<std::string>& inputs = {});
    // Runs one coupling step: the DEM branch runs `demSubsteps` sub-steps of `context.dt / demSubsteps`.
    void step(const StepContext& context);
    void setDemSubsteps(int substeps) { *demSubsteps_ = substeps; }
    int demSubsteps() const { return *demSubsteps_; }
    // Runs the outer graph's tasks one after the other (the DEM branch, then the gas branch, ...) instead
    // of concurrently: TaskGraph::setSequential, for benchmarks that measure what the concurrency saves.
    void setSequential(bool sequential) { outer_.setSequential(sequential); }

    const TaskGraph& outer() const { return outer_; }
    const TaskGraph* dem() const { return dem_.get(); }
    std::vector<TaskTime> profile() const;   // every node of both graphs
    std::string describe() const;
    std::string dot() const;

private:
    TaskGraph outer_ = TaskGraph::build({});
    // Heap-held so that the composite node's pointers survive moves of the StepGraph.
    std::unique_ptr<TaskGraph> dem_;
    std::vector<Phase> outerPhases_;
    std::shared_ptr<int> demSubsteps_ = std::make_shared<int>(1);
};

} // namespace cgdem::graph
