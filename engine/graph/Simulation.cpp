#include "engine/graph/Simulation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "mesh/InputError.hpp"

namespace cgdem::graph {

TimeStepping chooseTimeStepping(const CaseParams& params, std::optional<double> demDt) {
    TimeStepping t;
    if (params.gas) {
        t.couplingDt = params.gas->dt;
        if (demDt) {
            // The DEM step must divide the gas step: round the sub-step count up, never lengthen dt_dem.
            t.demSubsteps = std::max(1, static_cast<int>(std::ceil(t.couplingDt / *demDt * (1.0 - 1e-12))));
            t.demDt = t.couplingDt / t.demSubsteps;
        }
    } else if (demDt) {
        // Whole coupling steps up to the end time, each a whole number of DEM steps no longer than asked.
        const double end = params.time.end;
        const long couplingSteps = std::max(1L, static_cast<long>(std::ceil(end / kPureDemCouplingStep * (1.0 - 1e-12))));
        t.couplingDt = end / static_cast<double>(couplingSteps);
        t.demSubsteps = std::max(1, static_cast<int>(std::ceil(t.couplingDt / *demDt * (1.0 - 1e-12))));
        t.demDt = t.couplingDt / t.demSubsteps;
    } else {
        throw std::invalid_argument("nothing to simulate: the case has neither [gas] nor [particles]");
    }
    return t;
}

namespace {
// A section the config enables but no registered effect simulates would be silently ignored: refuse it.
void requireEffectsFor(const CaseParams& params, const Scene& scene) {
    // An effect of a family is named "family" or "family.something" (the DEM effect is "dem").
    auto any = [&](const std::string& prefix) {
        const std::string family = prefix.substr(0, prefix.size() - 1);
        for (const Effect* e : scene.effects) if (e->name == family || e->name.rfind(prefix, 0) == 0) return true;
        return false;
    };
    if (params.particles && !any("dem."))
        throw std::invalid_argument(params.configFile.filename().string() + ": [particles] is set but this build registers no DEM effect to simulate it");
    if (params.gas && !any("gas."))
        throw std::invalid_argument(params.configFile.filename().string() + ": [gas] is set but this build registers no gas effect to simulate it");
    // A section of an effect's own keys (CGDEM_REGISTER_CONFIG_SECTION) means the case asks for that effect.
    for (const auto& [path, values] : params.effectSections) {
        const std::string& effect = config::SectionRegistry::instance().effectOf(path);
        if (!effect.empty() && !scene.has(effect))
            throw std::invalid_argument(fmt::format("{}: [{}] is set but its effect {} is not part of this scene (it needs "
                                                    "what the section's help says, e.g. [particles])",
                                                    params.configFile.filename().string(), path, effect));
    }
    if (params.gas && params.particles && !any("coupling."))
        throw std::invalid_argument(params.configFile.filename().string() + ": [gas] and [particles] are set but this build registers no coupling effect between them");
}
} // namespace

Simulation::Simulation(const CaseParams& params, std::shared_ptr<const mesh::Mesh> mesh, const EffectRegistry& registry)
    : params_(params), scene_(Scene::fromParams(params, registry)) {
    requireEffectsFor(params_, scene_);
    state_.params = &params_;
    state_.mesh = std::move(mesh);
    state_.memory.push_back({"mesh", [m = state_.mesh] { return m ? m->memoryBytes() : std::size_t(0); }});
    state_.memory.push_back({"fields", [fields = &state_.fields] { return fields->totalBytes(); }});
    // The store's carried fields first: the subsystems' own sections check their state against them.
    FieldStore* fields = &state_.fields;
    state_.checkpointSections.push_back({"fields", [fields](std::ostream& out) { fields->saveCheckpoint(out); },
                                         [fields](std::istream& in) { fields->loadCheckpoint(in); }});
    graph_ = StepGraph::build(scene_, params_, state_);
    // Output views of the declared cell and parcel fields, after any an effect listed by hand.
    for (FieldStore::OutputView& view : state_.fields.outputViews(Location::Cell))
        state_.cellFields.push_back({view.name, view.components, std::move(view.real), std::move(view.integer)});
    for (FieldStore::OutputView& view : state_.fields.outputViews(Location::Parcel))
        state_.parcelFields.push_back({view.name, view.components, std::move(view.real), std::move(view.integer)});
    stepping_ = chooseTimeStepping(params_, state_.demDt);
    graph_.setDemSubsteps(std::max(1, stepping_.demSubsteps));
}

void Simulation::run(double endTime, const std::function<void(const StepContext&)>& afterStep) {
    // Steps are counted, not accumulated, so that the end time is hit without round-off drift.
    const long lastStep = static_cast<long>(std::llround(endTime / stepping_.couplingDt));
    while (state_.step < lastStep) {
        StepContext context;
        context.step = state_.step;
        context.time = state_.step * stepping_.couplingDt;
        context.dt = stepping_.couplingDt;
        try {
            graph_.step(context);
        } catch (const InstabilityError& error) {
            std::string message = error.what();
            for (const auto& cause : state_.instabilityCauses)
                if (const std::string sentence = cause(); !sentence.empty()) message += "; likely cause: " + sentence;
            throw InstabilityError(message);
        }
        ++state_.step;
        state_.time = state_.step * stepping_.couplingDt;
        if (afterStep) afterStep(context);
    }
}

} // namespace cgdem::graph
