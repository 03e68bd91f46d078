#include "engine/graph/Scene.hpp"

#include <algorithm>
#include <set>
#include <sstream>

namespace cgdem::graph {

Scene Scene::fromParams(const CaseParams& params, const EffectRegistry& registry) {
    Scene scene;
    for (const Effect& effect : registry.effects())
        if (effect.enabled && effect.enabled(params)) scene.effects.push_back(&effect);
    return scene;
}

bool Scene::has(const std::string& effectName) const {
    return std::any_of(effects.begin(), effects.end(), [&](const Effect* e) { return e->name == effectName; });
}

StepGraph StepGraph::build(const Scene& scene, const CaseParams& params, SimulationState& state,
                           const std::vector<std::string>& inputs) {
    StepGraph result;
    std::vector<Task> demTasks, outerTasks;
    for (const Effect* effect : scene.effects) {
        std::vector<Task> tasks = effect->makeTasks ? effect->makeTasks(params, state) : std::vector<Task>{};
        for (Task& task : tasks) {
            if (effect->phase == Phase::DemSubstep) {
                demTasks.push_back(std::move(task));
            } else {
                outerTasks.push_back(std::move(task));
                result.outerPhases_.push_back(effect->phase);
            }
        }
    }
    {
        // Optional reads are resolved against every task of the step, inner and outer, before the graphs split.
        std::vector<Task> all;
        for (Task& t : demTasks) all.push_back(std::move(t));
        for (Task& t : outerTasks) all.push_back(std::move(t));
        resolveOptionalReads(all, inputs);
        const std::size_t nDem = demTasks.size();
        for (std::size_t k = 0; k < all.size(); ++k) (k < nDem ? demTasks[k] : outerTasks[k - nDem]) = std::move(all[k]);
    }
    if (!demTasks.empty()) {
        // The composite node sees the inner graph's external fields: what it reads from outside and what
        // it writes. Inner reads of fields produced outside must be previous-step reads (the DEM branch
        // runs from state(n), concurrently with the gas branch).
        std::set<std::string> innerWrites;
        for (const Task& t : demTasks) innerWrites.insert(t.writes.begin(), t.writes.end());
        std::set<std::string> externalReads, externalPrevious;
        for (const Task& t : demTasks) {
            for (const auto& f : t.reads) if (!innerWrites.count(f)) externalReads.insert(f);
            for (const auto& f : t.readsPrevious) if (!innerWrites.count(f)) externalPrevious.insert(f);
        }
        std::vector<std::string> innerInputs(inputs);
        innerInputs.insert(innerInputs.end(), externalReads.begin(), externalReads.end());
        innerInputs.insert(innerInputs.end(), externalPrevious.begin(), externalPrevious.end());
        result.dem_ = std::make_unique<TaskGraph>(TaskGraph::build(std::move(demTasks), innerInputs, &state.fields));
        Task composite;
        composite.name = "dem.substeps";
        composite.reads.assign(externalReads.begin(), externalReads.end());
        composite.readsPrevious.assign(externalPrevious.begin(), externalPrevious.end());
        composite.writes.assign(innerWrites.begin(), innerWrites.end());
        TaskGraph* inner = result.dem_.get();
        composite.body = [inner, substeps = result.demSubsteps_](const StepContext& context) {
            StepContext sub = context;
            sub.dt = context.dt / *substeps;
            for (int s = 0; s < *substeps; ++s) {
                sub.substep = s;
                sub.time = context.time + s * sub.dt;
                inner->run(sub);
            }
        };
        outerTasks.insert(outerTasks.begin(), std::move(composite));
        result.outerPhases_.insert(result.outerPhases_.begin(), Phase::DemSubstep);
    }
    result.outer_ = TaskGraph::build(std::move(outerTasks), inputs, &state.fields);
    return result;
}

void StepGraph::step(const StepContext& context) { outer_.run(context); }

std::vector<TaskTime> StepGraph::profile() const {
    std::vector<TaskTime> out;
    auto add = [&](const TaskGraph& graph, auto phaseOf) {
        const auto seconds = graph.taskSeconds();
        const auto runs = graph.taskRuns();
        for (std::size_t t = 0; t < graph.tasks().size(); ++t)
            out.push_back({graph.tasks()[t].name, phaseOf(t), seconds[t], runs[t]});
    };
    add(outer_, [&](std::size_t t) { return std::string(phaseName(outerPhases_[t])); });
    if (dem_) add(*dem_, [](std::size_t) { return std::string(phaseName(Phase::DemSubstep)); });
    return out;
}

std::string StepGraph::describe() const {
    std::ostringstream out;
    out << "step graph\n" << outer_.describe();
    if (dem_) out << "\ndem.substeps (inner graph, run " << *demSubsteps_ << "x per step)\n" << dem_->describe();
    return out.str();
}

std::string StepGraph::dot() const {
    if (!dem_) return outer_.dot();
    // Two clusters: the outer step graph and the inner DEM sub-step graph.
    std::ostringstream out;
    std::string outer = outer_.dot(), inner = dem_->dot();
    auto body = [](const std::string& d) { return d.substr(d.find('{') + 1, d.rfind('}') - d.find('{') - 1); };
    out << "digraph cgdem {\n  compound=true;\n  subgraph cluster_step {\n    label=\"step\";" << body(outer)
        << "  }\n  subgraph cluster_dem {\n    label=\"dem.substeps\";" << body(inner) << "  }\n}\n";
    return out.str();
}

} // namespace cgdem::graph
