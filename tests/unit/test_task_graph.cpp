// The task graph derives its edges from declared fields, refuses what cannot be ordered, runs concurrent
// branches, and times every node; the scene holds only the effects the case calls for.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>

#include "engine/graph/Scene.hpp"

using namespace cgdem;
using namespace cgdem::graph;
using ::testing::HasSubstr;

namespace {
Task makeTask(std::string name, std::vector<std::string> reads, std::vector<std::string> writes,
              std::function<void(const StepContext&)> body = {}) {
    Task t;
    t.name = std::move(name);
    t.reads = std::move(reads);
    t.writes = std::move(writes);
    t.body = std::move(body);
    return t;
}

int indexOf(const TaskGraph& g, const std::string& name) {
    for (std::size_t i = 0; i < g.tasks().size(); ++i) if (g.tasks()[i].name == name) return static_cast<int>(i);
    return -1;
}
} // namespace

TEST(TaskGraph, EdgesFollowFieldsAndOrderIsRespected) {
    std::vector<std::string> log;
    std::mutex m;
    auto logger = [&](std::string s) { return [&, s](const StepContext&) { std::lock_guard l(m); log.push_back(s); }; };
    std::vector<Task> tasks;
    tasks.push_back(makeTask("c.drag", {"voidage", "gas.u"}, {"drag"}, logger("drag")));
    tasks.push_back(makeTask("c.voidage", {"positions"}, {"voidage"}, logger("voidage")));
    tasks.push_back(makeTask("gas.solve", {}, {"gas.u"}, logger("gas")));
    tasks.push_back(makeTask("dem.move", {}, {"positions"}, logger("dem")));
    TaskGraph g = TaskGraph::build(std::move(tasks));
    EXPECT_EQ(g.edges().size(), 3u);
    for (int run = 0; run < 20; ++run) {
        log.clear();
        g.run({});
        ASSERT_EQ(log.size(), 4u);
        auto pos = [&](const std::string& s) { return std::find(log.begin(), log.end(), s) - log.begin(); };
        EXPECT_LT(pos("dem"), pos("voidage"));
        EXPECT_LT(pos("voidage"), pos("drag"));
        EXPECT_LT(pos("gas"), pos("drag"));
    }
    const auto runs = g.taskRuns();
    for (long r : runs) EXPECT_EQ(r, 20);
}

TEST(TaskGraph, PreviousValueReadOrdersReaderBeforeWriter) {
    std::vector<Task> tasks;
    Task reader = makeTask("dem.forces", {}, {"dem.f"});
    reader.readsPrevious = {"fluid_force"};
    tasks.push_back(std::move(reader));
    tasks.push_back(makeTask("coupling.drag", {"dem.f"}, {"fluid_force"}));
    TaskGraph g = TaskGraph::build(std::move(tasks));
    ASSERT_EQ(g.edges().size(), 1u);
    EXPECT_EQ(g.tasks()[g.edges()[0].from].name, "dem.forces");
}

TEST(TaskGraph, BranchesWithoutSharedFieldsRunConcurrently) {
    // Two independent tasks that each wait for the other to have started: only a graph that runs them
    // concurrently finishes (bounded wait so a serial graph fails instead of hanging).
    std::atomic<int> started{0};
    std::atomic<bool> overlapped{true};
    auto body = [&](const StepContext&) {
        ++started;
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
        while (started.load() < 2 && std::chrono::steady_clock::now() < until) std::this_thread::yield();
        if (started.load() < 2) overlapped = false;
    };
    std::vector<Task> tasks{makeTask("dem.a", {}, {"x"}, body), makeTask("gas.b", {}, {"y"}, body)};
    TaskGraph g = TaskGraph::build(std::move(tasks));
    g.run({});
    EXPECT_TRUE(overlapped.load());
}

TEST(TaskGraph, SequentialRunsTheTasksOneAfterTheOtherInOrder) {
    // The bench-only sequential mode: the same tasks, in order(), never two at once, on the calling thread.
    std::atomic<int> running{0};
    std::atomic<bool> overlapped{false};
    std::vector<std::string> log;
    std::vector<std::thread::id> threads;
    std::mutex m;
    auto body = [&](std::string name) {
        return [&, name](const StepContext&) {
            if (++running > 1) overlapped = true;
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
            std::lock_guard l(m);
            log.push_back(name);
            threads.push_back(std::this_thread::get_id());
            --running;
        };
    };
    std::vector<Task> tasks{makeTask("dem.a", {}, {"x"}, body("a")), makeTask("gas.b", {}, {"y"}, body("b")),
                            makeTask("c.join", {"x", "y"}, {"z"}, body("join"))};
    TaskGraph g = TaskGraph::build(std::move(tasks));
    g.setSequential(true);
    g.run({});
    EXPECT_FALSE(overlapped.load());
    EXPECT_EQ(log, (std::vector<std::string>{"a", "b", "join"}));
    for (const auto& id : threads) EXPECT_EQ(id, std::this_thread::get_id());
    for (long r : g.taskRuns()) EXPECT_EQ(r, 1);
    // And back to the flow graph.
    g.setSequential(false);
    log.clear();
    g.run({});
    EXPECT_EQ(log.size(), 3u);
    EXPECT_EQ(log.back(), "join");
}

TEST(TaskGraph, MissingProducerIsReportedByName) {
    std::vector<Task> tasks{makeTask("coupling.drag", {"voidage"}, {"drag"})};
    try {
        TaskGraph::build(std::move(tasks));
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("field 'voidage' read by task 'coupling.drag' has no producer"));
    }
    std::vector<Task> again{makeTask("coupling.drag", {"voidage"}, {"drag"})};
    EXPECT_NO_THROW(TaskGraph::build(std::move(again), {"voidage"}));   // an external input is fine
}

TEST(TaskGraph, TwoWritersAndCyclesAreRefused) {
    std::vector<Task> two{makeTask("a", {}, {"f"}), makeTask("b", {}, {"f"})};
    EXPECT_THAT([&] { TaskGraph::build(std::move(two)); },
                ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("field 'f' has two writers, 'a' and 'b'")));
    std::vector<Task> cycle{makeTask("a", {"g"}, {"f"}), makeTask("b", {"f"}, {"g"})};
    EXPECT_THAT([&] { TaskGraph::build(std::move(cycle)); },
                ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("cycle through tasks a, b")));
}

TEST(TaskGraph, ExceptionInANodeStopsDependentsAndPropagates) {
    bool dependentRan = false;
    std::vector<Task> tasks{makeTask("a", {}, {"f"}, [](const StepContext&) { throw std::runtime_error("boom"); }),
                            makeTask("b", {"f"}, {"g"}, [&](const StepContext&) { dependentRan = true; })};
    TaskGraph g = TaskGraph::build(std::move(tasks));
    EXPECT_THROW(g.run({}), std::runtime_error);
    EXPECT_FALSE(dependentRan);
    // The graph is reusable after a failure.
    EXPECT_THROW(g.run({}), std::runtime_error);
}

TEST(TaskGraph, NodeTimesAccumulate) {
    std::vector<Task> tasks{makeTask("sleep", {}, {"f"}, [](const StepContext&) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    })};
    TaskGraph g = TaskGraph::build(std::move(tasks));
    for (int i = 0; i < 4; ++i) g.run({});
    EXPECT_GE(g.taskSeconds()[0], 0.019);
    EXPECT_LT(g.taskSeconds()[0], 1.0);
}

// --- scene: only what the case calls for -------------------------------------------------------------

namespace {
// A registry local to the test with effects of each family, enabled the way the real ones are.
EffectRegistry testRegistry() {
    EffectRegistry r;
    auto effect = [](std::string name, Phase phase, std::function<bool(const CaseParams&)> on,
                     std::vector<std::string> reads, std::vector<std::string> previous, std::vector<std::string> writes) {
        Effect e;
        e.name = name;
        e.phase = phase;
        e.enabled = std::move(on);
        e.makeTasks = [=](const CaseParams&, SimulationState&) {
            Task t;
            t.name = name;
            t.reads = reads;
            t.readsPrevious = previous;
            t.writes = writes;
            t.body = [](const StepContext&) {};
            return std::vector<Task>{t};
        };
        return e;
    };
    auto hasParticles = [](const CaseParams& p) { return p.particles.has_value(); };
    auto hasGas = [](const CaseParams& p) { return p.gas.has_value(); };
    auto coupled = [](const CaseParams& p) { return p.gas && p.particles; };
    r.add(effect("dem.forces", Phase::DemSubstep, hasParticles, {}, {"dem.position", "coupling.fluid_force"}, {"dem.force"}));
    r.add(effect("dem.integrate", Phase::DemSubstep, hasParticles, {"dem.force"}, {}, {"dem.position"}));
    r.add(effect("gas.piso", Phase::Advance, hasGas, {}, {"coupling.exchange"}, {"gas.velocity"}));
    r.add(effect("coupling.voidage", Phase::Couple, coupled, {"dem.position"}, {}, {"coupling.voidage"}));
    r.add(effect("coupling.drag", Phase::Couple, coupled, {"coupling.voidage", "gas.velocity", "dem.position"}, {},
                 {"coupling.fluid_force", "coupling.exchange"}));
    return r;
}
} // namespace

TEST(Scene, PureDemHasNoGasOrCouplingNodes) {
    EffectRegistry registry = testRegistry();
    CaseParams params;
    params.particles.emplace();
    const Scene scene = Scene::fromParams(params, registry);
    SimulationState state;
    // Without coupling, the fluid force is no field of this graph: it must be an input or refused.
    EXPECT_THROW(StepGraph::build(scene, params, state), std::invalid_argument);
    StepGraph graph = StepGraph::build(scene, params, state, {"coupling.fluid_force"});
    for (const TaskTime& t : graph.profile()) {
        EXPECT_THAT(t.name, ::testing::Not(::testing::StartsWith("gas.")));
        EXPECT_THAT(t.name, ::testing::Not(::testing::StartsWith("coupling.")));
    }
    EXPECT_TRUE(scene.has("dem.forces"));
    ASSERT_NE(graph.dem(), nullptr);
    graph.setDemSubsteps(7);
    graph.step({});
    for (const TaskTime& t : graph.profile()) EXPECT_EQ(t.runs, t.name == "dem.substeps" ? 1 : 7) << t.name;
}

TEST(Scene, PureGasHasNoDemNodes) {
    EffectRegistry registry = testRegistry();
    CaseParams params;
    params.gas.emplace();
    const Scene scene = Scene::fromParams(params, registry);
    SimulationState state;
    StepGraph graph = StepGraph::build(scene, params, state, {"coupling.exchange"});
    EXPECT_EQ(graph.dem(), nullptr);
    ASSERT_EQ(graph.profile().size(), 1u);
    EXPECT_EQ(graph.profile()[0].name, "gas.piso");
}

TEST(Scene, CoupledSceneRunsDemAndGasBranchesFromTheSameState) {
    EffectRegistry registry = testRegistry();
    CaseParams params;
    params.gas.emplace();
    params.particles.emplace();
    const Scene scene = Scene::fromParams(params, registry);
    SimulationState state;
    StepGraph graph = StepGraph::build(scene, params, state);
    const TaskGraph& outer = graph.outer();
    const int dem = indexOf(outer, "dem.substeps"), gas = indexOf(outer, "gas.piso"), drag = indexOf(outer, "coupling.drag");
    ASSERT_GE(dem, 0);
    ASSERT_GE(gas, 0);
    // No edge between the branches; both precede the drag (which overwrites what they read).
    for (const Edge& e : outer.edges()) {
        EXPECT_FALSE((e.from == dem && e.to == gas) || (e.from == gas && e.to == dem));
    }
    bool demBeforeDrag = false, gasBeforeDrag = false;
    for (const Edge& e : outer.edges()) {
        demBeforeDrag |= e.from == dem && e.to == drag;
        gasBeforeDrag |= e.from == gas && e.to == drag;
    }
    EXPECT_TRUE(demBeforeDrag);
    EXPECT_TRUE(gasBeforeDrag);
    EXPECT_THAT(graph.dot(), HasSubstr("cluster_dem"));
}
