#include "engine/graph/Effect.hpp"

#include <algorithm>
#include <stdexcept>

namespace cgdem::graph {

const char* phaseName(Phase phase) {
    switch (phase) {
    case Phase::DemSubstep: return "dem-substep";
    case Phase::Advance: return "advance";
    case Phase::Couple: return "couple";
    case Phase::Output: return "output";
    }
    return "?";
}

EffectRegistry& EffectRegistry::instance() {
    static EffectRegistry registry;   // function-local: safe against static-initialisation order
    return registry;
}

void EffectRegistry::add(Effect effect) {
    if (find(effect.name)) throw std::logic_error("effect registered twice: " + effect.name);
    effects_.push_back(std::move(effect));
    // A fixed order independent of link order: the scene and its graph are then reproducible.
    std::sort(effects_.begin(), effects_.end(), [](const Effect& a, const Effect& b) { return a.name < b.name; });
}

const Effect* EffectRegistry::find(const std::string& name) const {
    for (const Effect& e : effects_) if (e.name == name) return &e;
    return nullptr;
}

} // namespace cgdem::graph
