#pragma once
// Effects are the unit a scene switches on: each lives in its own file and registers itself by name with
// CGDEM_REGISTER_EFFECT. An effect says when the scene needs it (from the case parameters), allocates its
// own state on demand, and contributes tasks to one phase of the step. "none" in the config means the
// effect is not registered into the scene at all: no node, no arrays (unlike OpenFOAM's No* models).
#include <functional>
#include <string>
#include <vector>

#include "engine/graph/CaseParams.hpp"
#include "engine/graph/Task.hpp"

namespace cgdem::graph {

struct SimulationState;

// Where an effect's tasks run inside one gas (coupling) step:
//   DemSubstep — repeated k = dt_gas / dt_dem times in the DEM branch, concurrently with the gas branch;
//   Advance    — once per step, concurrently with the DEM branch (the gas solver);
//   Couple     — after both branches joined (locate, voidage, smoothing, drag, exchange fields);
//   Output     — last (probes, VTK, statistics) when due.
enum class Phase { DemSubstep, Advance, Couple, Output };
const char* phaseName(Phase phase);

struct Effect {
    std::string name;       // "family.effect", the name the graph shows
    Phase phase = Phase::Advance;
    std::string summary;    // one line for `cgdem check`
    std::function<bool(const CaseParams&)> enabled;
    // Allocates what the effect needs in the state (only called when enabled) and returns its tasks.
    std::function<std::vector<Task>(const CaseParams&, SimulationState&)> makeTasks;
};

class EffectRegistry {
public:
    static EffectRegistry& instance();
    void add(Effect effect);     // throws std::logic_error on a duplicate name
    const std::vector<Effect>& effects() const { return effects_; }
    const Effect* find(const std::string& name) const;

private:
    std::vector<Effect> effects_;
};

namespace detail {
struct EffectRegistrar {
    explicit EffectRegistrar(Effect effect) { EffectRegistry::instance().add(std::move(effect)); }
};
} // namespace detail

} // namespace cgdem::graph

#define CGDEM_EFFECT_CONCAT_INNER(a, b) a##b
#define CGDEM_EFFECT_CONCAT(a, b) CGDEM_EFFECT_CONCAT_INNER(a, b)
// Registers an Effect built by the expression at static-initialisation time (the engine and io libraries
// are linked whole-archive so no registration is dropped).
#define CGDEM_REGISTER_EFFECT(...)                                                                           \
    static const ::cgdem::graph::detail::EffectRegistrar CGDEM_EFFECT_CONCAT(cgdemEffectRegistrar_, __LINE__)( \
        __VA_ARGS__)
