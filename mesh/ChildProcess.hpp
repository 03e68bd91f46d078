#pragma once
// Runs a task in a forked child process and brings its result back through a pipe, so that a crash, an
// abort or a runaway allocation inside third-party code ends the child, not the solver. gmsh 4.8 trusts
// the counts and tags of a .msh file: corrupt files found by tests/fuzz/fuzz_msh made it dereference
// null nodes in getElements and read binary blocks at offsets its own header parsing had got wrong. The
// .msh pre-check refuses what it can name; the child process turns whatever it cannot foresee into an
// InputError instead of a segmentation fault.
//
// The child runs only the task (one thread, no logging, stdout on /dev/null: gmsh and METIS print past
// their verbosity options), under an address-space limit of its current size plus memoryBudgetBytes,
// and leaves with _exit so that no parent state (atexit handlers, buffered streams) runs twice. It is
// killed if the parent dies. Calls from several threads take turns (one child at a time).
#include <cstdint>
#include <functional>
#include <string>

namespace cgdem::mesh {

struct ChildOutcome {
    enum class Kind {
        Value,        // the task returned: payload holds its bytes
        InputError,   // the task threw cgdem::InputError: payload holds its message
        Failure,      // the task threw another exception: payload holds its message
        Died          // the child ended without a complete answer: death says how
    };
    Kind kind = Kind::Died;
    std::string payload;
    std::string death;   // e.g. "signal 11 (Segmentation fault)", "exit code 1"
};

// Half of the machine's physical memory: generous for reading or meshing, small enough that a corrupt
// count cannot push the workstation into swap.
std::uint64_t defaultChildMemoryBudget();

ChildOutcome runInChildProcess(const std::function<std::string()>& task, std::uint64_t memoryBudgetBytes);

} // namespace cgdem::mesh
