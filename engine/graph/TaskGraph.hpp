#pragma once
// A oneTBB flow graph built once from tasks and executed once per step (broadcast start node, one
// continue_node per task, edges from the declared fields), with the wall time of every node accumulated.
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "engine/graph/FieldStore.hpp"
#include "engine/graph/Task.hpp"

namespace cgdem::graph {

struct Edge {
    int from, to;
    std::string field;    // the field that orders the two tasks (first one found)
};

class TaskGraph {
public:
    // Throws std::invalid_argument naming the field and tasks when a read has no producer (and is not an
    // input), a field has two writers, or the edges form a cycle.
    // Names that are fields of `store` give each task its access (TaskAccess): in a checking run
    // (FieldStore::checking) the graph runs sequentially and a handle refuses what its task did not declare.
    static TaskGraph build(std::vector<Task> tasks, const std::vector<std::string>& inputs = {},
                           FieldStore* store = nullptr);

    TaskGraph(TaskGraph&&) noexcept;
    TaskGraph& operator=(TaskGraph&&) noexcept;
    ~TaskGraph();

    void run(const StepContext& context);
    // Sequential: run() executes the tasks one after the other in order() on the calling thread instead of
    // through the flow graph (each task may still run parallel loops inside). For measuring what the
    // concurrency of independent branches saves (tests/bench); results are the same either way.
    void setSequential(bool sequential) { sequential_ = sequential; }
    bool sequential() const { return sequential_; }

    const std::vector<Task>& tasks() const { return tasks_; }
    const std::vector<Edge>& edges() const { return edges_; }
    // Tasks in a topological order (deterministic: ties broken by insertion order).
    const std::vector<int>& order() const { return order_; }
    // Accumulated wall time of each task [s], in task order, and how often each ran.
    std::vector<double> taskSeconds() const;
    std::vector<long> taskRuns() const;
    // What each task may touch in the store the graph was built with (empty without one), in task order.
    const std::vector<TaskAccess>& access() const;
    std::string describe() const;   // nodes and edges as text
    std::string dot() const;        // Graphviz

private:
    TaskGraph();
    struct Flow;
    std::vector<Task> tasks_;
    std::vector<Edge> edges_;
    std::vector<int> order_;
    std::unique_ptr<Flow> flow_;
    bool sequential_ = false;
};

} // namespace cgdem::graph
