#pragma once
// The state one run owns: parameters, the mesh, and the subsystems that the scene's effects allocate on
// demand (a subsystem that no effect asked for is never created: no gas arrays in a pure DEM run).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <typeindex>
#include <typeinfo>
#include <utility>
#include <vector>

#include "engine/graph/CaseParams.hpp"
#include "engine/graph/FieldStore.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::graph {

struct SimulationState {
    const CaseParams* params = nullptr;
    std::shared_ptr<const mesh::Mesh> mesh;
    double time = 0.0;      // simulated time [s]
    long step = 0;          // completed coupling steps

    // Every cell, face, parcel and global quantity the scene's effects declare (engine/graph/FieldStore.hpp):
    // output, checkpoints and memory reporting iterate over it.
    FieldStore fields;

    // Set by the DEM effects when they are built: the DEM time step they need [s]. The simulation derives
    // the number of sub-steps per coupling step from it.
    std::optional<double> demDt;

    // What the writers, probes and results read, so they need no physics types: the views of every field of
    // `fields` with a VTK name (appended by Simulation once the graph is built; the turbulence model's
    // arrays are still listed here by hand). A field has either real or integer values: nCells x components
    // (cell fields) or nParcels x components (parcel fields).
    struct OutputField {
        std::string name;
        int components = 1;
        std::function<std::span<const double>()> real;
        std::function<std::span<const std::int64_t>()> integer;
    };
    std::vector<OutputField> cellFields;
    std::vector<OutputField> parcelFields;
    std::function<std::span<const double>()> parcelPositions;   // 3 per parcel; empty without parcels

    // Files a subsystem wants in the output folder once, at the start of a run (e.g. the EMMS H_d table
    // actually used), by file name; the runner writes them atomically.
    std::map<std::string, std::function<std::string()>> outputFiles;

    // Scalars for summary.json and the log by dotted key ("parcels", "conservation.parcels_lost", ...).
    std::map<std::string, std::function<double()>> summaryValues;
    std::map<std::string, std::function<long long()>> summaryCounts;   // integers (parcel counts, ...)

    // What a subsystem knows may make a run diverge, from its current state: each returns a sentence, or
    // nothing if it does not apply. Simulation::run appends them to the message of an InstabilityError, so
    // the error says why (the check that failed is often far from the cause).
    std::vector<std::function<std::string()>> instabilityCauses;

    // What may make a finished run's answer untrustworthy (a Courant number above its range, a bed of
    // clamped voidage, ...): each returns a sentence naming the key and what to do, or nothing. Evaluated at
    // the end of a run for the log, the terminal and summary.json "warnings".
    std::vector<std::function<std::string()>> warnings;

    // Each subsystem reports its heap bytes under a name ("mesh", "parcels", "gas", ...) for the summary.
    struct MemoryReporter {
        std::string name;
        std::function<std::size_t()> bytes;
    };
    std::vector<MemoryReporter> memory;

    // Everything a restart must restore for a bitwise-identical continuation (io/Checkpoint.hpp). Each
    // subsystem that carries state from one step to the next (positions, velocities, contact history,
    // counters, RNG state, solver fields, held exchange fields) registers one section under a unique name
    // when its effect is built; the time loop's own step and time are saved by io. `load` runs on a state
    // freshly built from the same config and mesh and must read exactly what `save` wrote (a short read or
    // leftover bytes are refused). Helpers for arrays: engine/graph/CheckpointStream.hpp.
    struct CheckpointSection {
        std::string name;
        std::function<void(std::ostream&)> save;
        std::function<void(std::istream&)> load;
    };
    std::vector<CheckpointSection> checkpointSections;

    // Subsystems are owned through type-erased holders so that this header needs no physics headers; the
    // owning effect keeps a typed pointer. Destroyed in reverse order of creation.
    template <class T, class... Args>
    T& emplace(Args&&... args) {
        auto owned = std::make_shared<T>(std::forward<Args>(args)...);
        T& ref = *owned;
        subsystems_.push_back({std::type_index(typeid(T)), std::move(owned)});
        return ref;
    }
    // The first subsystem of type T, or nullptr: effects of one family share their subsystem this way
    // whatever order they are built in.
    template <class T>
    T* find() const {
        for (const auto& [type, pointer] : subsystems_)
            if (type == std::type_index(typeid(T))) return static_cast<T*>(pointer.get());
        return nullptr;
    }
    ~SimulationState() { while (!subsystems_.empty()) subsystems_.pop_back(); }

private:
    std::vector<std::pair<std::type_index, std::shared_ptr<void>>> subsystems_;
};

} // namespace cgdem::graph
