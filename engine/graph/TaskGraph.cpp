#include "engine/graph/TaskGraph.hpp"

#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/flow_graph.h>

namespace cgdem::graph {

struct TaskGraph::Flow {
    tbb::flow::graph graph;
    tbb::flow::broadcast_node<tbb::flow::continue_msg> start{graph};
    std::vector<std::unique_ptr<tbb::flow::continue_node<tbb::flow::continue_msg>>> nodes;
    const StepContext* context = nullptr;
    std::vector<double> seconds;
    std::vector<long> runs;
    std::atomic<bool> failed{false};
    std::mutex errorMutex;
    std::exception_ptr error;

    std::vector<TaskAccess> access;   // by task, when built with a store
    const FieldStore* fields = nullptr;   // the store the graph was built with (names in describe())
    FieldStore* store = nullptr;      // set in a checking run: the store told which task runs

    // Runs one task (unless an earlier one failed), records the first exception and the wall time.
    void execute(const Task& task, int t) {
        if (failed.load(std::memory_order_relaxed)) return;
        const auto begin = std::chrono::steady_clock::now();
        const TaskAccess* outer = store ? store->running() : nullptr;   // an inner graph runs inside a node
        try {
            if (store) store->setRunning(&access[t]);
            if (task.body) task.body(*context);
            if (store) store->setRunning(outer);
        } catch (...) {
            if (store) store->setRunning(outer);
            std::lock_guard lock(errorMutex);
            if (!error) error = std::current_exception();
            failed = true;
        }
        seconds[t] += std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
        ++runs[t];
    }
};

TaskGraph::TaskGraph() : flow_(std::make_unique<Flow>()) {}
TaskGraph::TaskGraph(TaskGraph&&) noexcept = default;
TaskGraph& TaskGraph::operator=(TaskGraph&&) noexcept = default;
TaskGraph::~TaskGraph() = default;

void resolveOptionalReads(std::vector<Task>& tasks, const std::vector<std::string>& inputs) {
    std::set<std::string> produced(inputs.begin(), inputs.end());
    for (const Task& task : tasks) produced.insert(task.writes.begin(), task.writes.end());
    for (Task& task : tasks) {
        auto resolve = [&](std::vector<std::string>& optional, std::vector<std::string>& into) {
            for (const std::string& field : optional) {
                if (produced.count(field)) {
                    into.push_back(field);
                    task.satisfiedReads.push_back(field);
                } else {
                    task.absentReads.push_back(field);
                }
            }
            optional.clear();
        };
        resolve(task.optionalReads, task.reads);
        resolve(task.optionalReadsPrevious, task.readsPrevious);
    }
}

TaskGraph TaskGraph::build(std::vector<Task> tasks, const std::vector<std::string>& inputs, FieldStore* store) {
    resolveOptionalReads(tasks, inputs);
    TaskGraph result;
    const int n = static_cast<int>(tasks.size());
    std::map<std::string, int> writerOf;
    std::set<std::string> names;
    for (int t = 0; t < n; ++t) {
        if (!names.insert(tasks[t].name).second)
            throw std::invalid_argument(fmt::format("task graph: two tasks are named '{}'", tasks[t].name));
        for (const std::string& field : tasks[t].writes) {
            auto [it, inserted] = writerOf.emplace(field, t);
            if (!inserted)
                throw std::invalid_argument(fmt::format("task graph: field '{}' has two writers, '{}' and '{}'", field,
                                                        tasks[it->second].name, tasks[t].name));
        }
    }
    const std::set<std::string> external(inputs.begin(), inputs.end());
    std::set<std::pair<int, int>> seen;
    auto addEdge = [&](int from, int to, const std::string& field) {
        if (from != to && seen.insert({from, to}).second) result.edges_.push_back({from, to, field});
    };
    for (int t = 0; t < n; ++t) {
        for (const std::string& field : tasks[t].reads) {
            auto it = writerOf.find(field);
            if (it != writerOf.end()) addEdge(it->second, t, field);
            else if (!external.count(field))
                throw std::invalid_argument(fmt::format("task graph: field '{}' read by task '{}' has no producer", field, tasks[t].name));
        }
        for (const std::string& field : tasks[t].readsPrevious) {
            auto it = writerOf.find(field);
            if (it != writerOf.end()) addEdge(t, it->second, field);
            else if (!external.count(field))
                throw std::invalid_argument(fmt::format("task graph: field '{}' (previous value) read by task '{}' has no producer", field, tasks[t].name));
        }
    }

    // Kahn's algorithm, smallest task index first: a deterministic order, and a cycle check.
    std::vector<int> indegree(n, 0);
    std::vector<std::vector<int>> successors(n);
    for (const Edge& e : result.edges_) { ++indegree[e.to]; successors[e.from].push_back(e.to); }
    std::set<int> ready;
    for (int t = 0; t < n; ++t) if (indegree[t] == 0) ready.insert(t);
    while (!ready.empty()) {
        const int t = *ready.begin();
        ready.erase(ready.begin());
        result.order_.push_back(t);
        for (int s : successors[t]) if (--indegree[s] == 0) ready.insert(s);
    }
    if (static_cast<int>(result.order_.size()) != n) {
        std::string members;
        for (int t = 0; t < n; ++t) if (indegree[t] > 0) members += (members.empty() ? "" : ", ") + tasks[t].name;
        throw std::invalid_argument(fmt::format("task graph: the fields form a cycle through tasks {}", members));
    }

    Flow& flow = *result.flow_;
    if (store) {
        for (const Task& task : tasks) {
            TaskAccess access{task.name, std::vector<std::uint8_t>(static_cast<std::size_t>(store->size()), TaskAccess::None)};
            auto mark = [&](const std::vector<std::string>& names, std::uint8_t mode) {
                for (const std::string& name : names)
                    if (const auto id = store->find(name)) access.modes[*id] |= mode;
            };
            mark(task.reads, TaskAccess::Read);
            mark(task.readsPrevious, TaskAccess::ReadPrevious);
            mark(task.writes, TaskAccess::Write);
            flow.access.push_back(std::move(access));
        }
        flow.fields = store;
        if (store->checking()) flow.store = store;
    }
    flow.seconds.assign(n, 0.0);
    flow.runs.assign(n, 0);
    result.tasks_ = std::move(tasks);
    for (int t = 0; t < n; ++t) {
        flow.nodes.push_back(std::make_unique<tbb::flow::continue_node<tbb::flow::continue_msg>>(
            flow.graph, [&flow, task = &result.tasks_[t], t](const tbb::flow::continue_msg&) { flow.execute(*task, t); }));
    }
    std::vector<bool> hasPredecessor(n, false);
    for (const Edge& e : result.edges_) {
        tbb::flow::make_edge(*flow.nodes[e.from], *flow.nodes[e.to]);
        hasPredecessor[e.to] = true;
    }
    for (int t = 0; t < n; ++t) if (!hasPredecessor[t]) tbb::flow::make_edge(flow.start, *flow.nodes[t]);
    return result;
}

void TaskGraph::run(const StepContext& context) {
    Flow& flow = *flow_;
    flow.context = &context;
    flow.failed = false;
    flow.error = nullptr;
    if (sequential_ || flow.store) {   // a checking run: one task at a time, so the running task is known
        for (int t : order_) flow.execute(tasks_[t], t);
    } else {
        flow.start.try_put(tbb::flow::continue_msg());
        flow.graph.wait_for_all();
    }
    if (flow.error) std::rethrow_exception(flow.error);
}

const std::vector<TaskAccess>& TaskGraph::access() const { return flow_->access; }

std::vector<double> TaskGraph::taskSeconds() const { return flow_->seconds; }
std::vector<long> TaskGraph::taskRuns() const { return flow_->runs; }

std::string TaskGraph::describe() const {
    std::ostringstream out;
    out << "nodes (" << tasks_.size() << ", in execution order):\n";
    for (int t : order_) {
        const Task& task = tasks_[t];
        out << "  " << task.name << "\n";
        auto list = [&](const char* label, const std::vector<std::string>& fields) {
            if (fields.empty()) return;
            out << "      " << label << ":";
            for (const auto& f : fields) {
                out << " " << f;
                // A field of the store says where it lives; the other names are stages that only order tasks.
                if (const auto id = flow_->fields ? flow_->fields->find(f) : std::nullopt)
                    out << " (" << locationName(flow_->fields->spec(*id).location) << ")";
            }
            out << "\n";
        };
        list("reads", task.reads);
        list("reads previous", task.readsPrevious);
        list("writes", task.writes);
        list("optional reads, satisfied", task.satisfiedReads);
        list("optional reads, absent (no enabled effect writes them)", task.absentReads);
    }
    out << "edges (" << edges_.size() << "):\n";
    for (const Edge& e : edges_) out << "  " << tasks_[e.from].name << " -> " << tasks_[e.to].name << "  [" << e.field << "]\n";
    return out.str();
}

std::string TaskGraph::dot() const {
    std::ostringstream out;
    out << "digraph cgdem {\n  rankdir=TB;\n  node [shape=box, fontname=\"Helvetica\"];\n";
    for (const Task& task : tasks_) out << "  \"" << task.name << "\";\n";
    for (const Edge& e : edges_)
        out << "  \"" << tasks_[e.from].name << "\" -> \"" << tasks_[e.to].name << "\" [label=\"" << e.field << "\"];\n";
    out << "}\n";
    return out.str();
}

} // namespace cgdem::graph
