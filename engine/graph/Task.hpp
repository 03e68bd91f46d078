#pragma once
// One node of the task graph: a name, the fields it reads and writes, and a body. The graph builder derives
// all ordering from the declared fields (Uintah-style), so a task never assumes who runs before it.
//
// Field rules (TaskGraph.cpp):
//   reads         — the value produced earlier in the same execution: edge writer -> reader;
//   readsPrevious — the value from the previous execution (state carried across steps): edge reader ->
//                   writer, so the writer never overwrites it while it is still being read;
//   writes        — exactly one task writes a field. A task may read and write the same field (in place).
// A field read with no writer is an error unless it is an external input of the graph (TaskGraph::build's
// `inputs`: state that exists before the graph runs, such as the mesh or the initial parcels).
//   optionalReads, optionalReadsPrevious — satisfied only if an enabled effect writes the field: the builder
//                   turns each into a read (or previous read) or records it in absentReads, which `cgdem
//                   graph` and `cgdem check` show, so a reader needs no copy of the producer's on/off condition.
// Names that are fields of the run's FieldStore (engine/graph/FieldStore.hpp) are also what the task may touch
// through their handles; the other names are stages that only order tasks.
#include <functional>
#include <string>
#include <vector>

namespace cgdem::graph {

// What every task of one execution shares: per-step decisions travel here, never in globals.
struct StepContext {
    long step = 0;          // gas (coupling) step index, starting at 0
    int substep = 0;        // DEM sub-step inside the gas step
    double time = 0.0;      // simulated time at the start of this execution [s]
    double dt = 0.0;        // time step of this execution [s]
    bool outputDue = false; // this step ends on an output time
};

struct Task {
    std::string name;                       // "family.effect", e.g. "dem.pair_contacts"
    std::vector<std::string> reads;
    std::vector<std::string> readsPrevious;
    std::vector<std::string> writes;
    std::function<void(const StepContext&)> body;
    std::vector<std::string> optionalReads;
    std::vector<std::string> optionalReadsPrevious;
    std::vector<std::string> absentReads;      // optional reads no task produces (set by the builder)
    std::vector<std::string> satisfiedReads;   // optional reads some task produces (set by the builder)
};

// Turns each task's optional reads into reads where a task of `tasks` writes the field or it is in `inputs`,
// and records the others in absentReads.
void resolveOptionalReads(std::vector<Task>& tasks, const std::vector<std::string>& inputs);

} // namespace cgdem::graph
