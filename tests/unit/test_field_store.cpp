// The field store (engine/graph/FieldStore.hpp):
//  * a parcel column registered by a test only, next to the DEM's own columns and the gas's forces on the
//    parcels, keeps its values with its parcel through insertion, removal and the DEM's spatial sort;
//  * in a checking store a handle refuses a read or write its task did not declare, naming both;
//  * a checkpoint restores every carried field and refuses a field set that differs, naming the field;
//  * the fields of a scene are those of its effects: the demo declares DEM and coupling fields, a pure DEM
//    case no coupling field, a pure gas case no parcel field (cgdem graph --fields lists them).
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <algorithm>
#include <random>
#include <sstream>

#include "engine/dem/DemSystem.hpp"
#include "engine/graph/FieldStore.hpp"
#include "engine/graph/Simulation.hpp"
#include "engine/graph/TaskGraph.hpp"
#include "io/CaseMesh.hpp"
#include "io/Config.hpp"

using namespace cgdem;
using dem::Vec3;
using ::testing::HasSubstr;

namespace {
graph::FieldSpec parcelSpec(const char* name) {
    graph::FieldSpec spec;
    spec.name = name;
    spec.owner = "test";
    spec.location = graph::Location::Parcel;
    spec.checkpointed = true;
    return spec;
}

std::int64_t tagOf(dem::ParcelId id) { return 1000 + 7 * id; }
Vec3 vectorOf(dem::ParcelId id) { return Vec3(0.5 * id, -1.0 * id, 3.0); }
} // namespace

TEST(ParcelColumns, ATestColumnFollowsItsParcelThroughInsertionRemovalAndSort) {
    dem::DemSettings settings;
    settings.rotation = true;
    settings.sortInterval = 1;   // every neighbour rebuild sorts
    dem::DemSystem system(settings);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 0.1);
    // Parcels far apart, inserted in random places: the spatial sort must reorder them.
    for (int k = 0; k < 200; ++k) system.insert(Vec3(u(rng), u(rng), u(rng)), Vec3::Zero(), 1e-4);
    graph::FieldStore& store = system.parcels.store;
    auto tag = store.declare<std::int64_t>(parcelSpec("test.tag"), 0, -1);
    auto vector = store.declare<Vec3>(parcelSpec("test.vector"), 0, Vec3::Zero());
    system.fluid.enable();
    ASSERT_EQ(tag.values().size(), 200u) << "a column declared late holds an entry per parcel present";
    EXPECT_EQ(tag.values()[17], -1) << "with its initial value";
    auto fill = [&] {
        for (std::size_t i = 0; i < system.parcels.size(); ++i) {
            tag.values()[i] = tagOf(system.parcels.id[i]);
            vector.values()[i] = vectorOf(system.parcels.id[i]);
            system.fluid.otherImpulse()[i] = 2.0 * vectorOf(system.parcels.id[i]);
        }
    };
    fill();
    for (int k = 0; k < 50; ++k) system.insert(Vec3(u(rng), u(rng), u(rng)), Vec3::Zero(), 1e-4);
    ASSERT_EQ(tag.values().size(), 250u) << "insertion grows every parcel column";
    EXPECT_EQ(tag.values()[230], -1);
    EXPECT_EQ(system.fluid.couplingCell()[230], -1);
    fill();

    std::vector<char> remove(system.parcels.size(), 0);
    for (std::size_t i = 0; i < remove.size(); i += 3) remove[i] = 1;
    system.remove(remove, true);
    ASSERT_EQ(system.parcels.size(), 250u - 84u);
    const std::vector<dem::ParcelId> before = system.parcels.id;
    system.updateNeighbours();   // a stale list: rebuilt, and sorted first
    ASSERT_NE(system.parcels.id, before) << "the sort must have reordered the parcels for the test to mean anything";
    ASSERT_EQ(tag.values().size(), system.parcels.size());
    for (std::size_t i = 0; i < system.parcels.size(); ++i) {
        const dem::ParcelId id = system.parcels.id[i];
        ASSERT_EQ(tag.values()[i], tagOf(id)) << "parcel " << i;
        ASSERT_EQ(vector.values()[i], vectorOf(id)) << "parcel " << i;
        ASSERT_EQ(system.fluid.otherImpulse()[i], 2.0 * vectorOf(id)) << "parcel " << i;
        ASSERT_EQ(system.parcels.inertia[i], 0.4 * system.parcels.mass[i] * system.parcels.radius[i] * system.parcels.radius[i]);
    }
}

TEST(ParcelColumns, ALeavingParcelHandsOnItsUnchargedImpulse) {
    dem::DemSettings settings;
    settings.rotation = false;
    dem::DemSystem system(settings);
    for (int k = 0; k < 4; ++k) system.insert(Vec3(0.01 * k, 0.0, 0.0), Vec3::Zero(), 1e-3);
    system.fluid.enable();
    for (std::size_t i = 0; i < 4; ++i) {
        system.fluid.unchargedImpulse()[i] = Vec3(1.0 + i, 0.0, 0.0);
        system.fluid.couplingCell()[i] = static_cast<std::int32_t>(10 + i);
    }
    system.remove({0, 1, 0, 1}, true);
    ASSERT_EQ(system.fluid.removedImpulse.size(), 2u);
    EXPECT_EQ(system.fluid.removedImpulse[0], Vec3(2.0, 0.0, 0.0));
    EXPECT_EQ(system.fluid.removedCell[1], 13);
    EXPECT_EQ(system.fluid.unchargedImpulse()[1], Vec3(3.0, 0.0, 0.0));
}

namespace {
struct TwoFieldGraph {
    graph::FieldStore store;
    graph::Field<double> a, b;
    TwoFieldGraph() {
        store.setChecking(true);
        graph::FieldSpec spec;
        spec.owner = "test";
        spec.location = graph::Location::Global;
        spec.name = "test.a";
        a = store.declare<double>(spec, 4, 0.0);
        spec.name = "test.b";
        b = store.declare<double>(spec, 4, 0.0);
    }
    graph::Task task(std::string name, std::vector<std::string> reads, std::vector<std::string> writes,
                     std::function<void(const graph::StepContext&)> body) {
        graph::Task t;
        t.name = std::move(name);
        t.reads = std::move(reads);
        t.writes = std::move(writes);
        t.body = std::move(body);
        return t;
    }
};
} // namespace

TEST(FieldAccess, DeclaredAccessPasses) {
    TwoFieldGraph g;
    std::vector<graph::Task> tasks;
    tasks.push_back(g.task("test.writer", {}, {"test.a"}, [&](const auto&) { g.a.write()[0] = 2.0; }));
    tasks.push_back(g.task("test.reader", {"test.a"}, {"test.b"}, [&](const auto&) { g.b.write()[0] = 3.0 * g.a.read()[0]; }));
    graph::TaskGraph graph = graph::TaskGraph::build(std::move(tasks), {}, &g.store);
    graph.run({});
    EXPECT_EQ(g.b.values()[0], 6.0);
    EXPECT_EQ(g.store.running(), nullptr) << "no task is running after the graph";
}

TEST(FieldAccess, AnUndeclaredWriteIsRefusedNamingTheTaskAndTheField) {
    TwoFieldGraph g;
    std::vector<graph::Task> tasks;
    tasks.push_back(g.task("test.writer", {}, {"test.a"}, [&](const auto&) { g.a.write()[0] = 2.0; }));
    // Reads a, declares it, and also writes b without declaring it.
    tasks.push_back(g.task("test.sneaky", {"test.a"}, {}, [&](const auto&) { g.b.write()[0] = g.a.read()[0]; }));
    graph::TaskGraph graph = graph::TaskGraph::build(std::move(tasks), {}, &g.store);
    try {
        graph.run({});
        FAIL() << "the undeclared write passed";
    } catch (const graph::FieldAccessError& error) {
        EXPECT_THAT(error.what(), HasSubstr("task 'test.sneaky' writes the field 'test.b'"));
    }
    EXPECT_EQ(g.b.values()[0], 0.0) << "refused before it wrote";
}

TEST(FieldAccess, AnUndeclaredReadAndAWriteThroughAReadAreRefused) {
    for (const bool declareAsRead : {false, true}) {
        TwoFieldGraph g;
        std::vector<graph::Task> tasks;
        tasks.push_back(g.task("test.writer", {}, {"test.a", "test.b"}, [&](const auto&) { g.a.write()[0] = 2.0; }));
        std::vector<std::string> reads;
        if (declareAsRead) reads.push_back("test.b");
        // A task that declares b as read may read it, not write it; one that does not declare it may do neither.
        tasks.push_back(g.task("test.other", reads, {}, [&](const auto&) {
            if (declareAsRead) g.b.write()[1] = 1.0;
            else (void)g.b.read()[1];
        }));
        graph::TaskGraph graph = graph::TaskGraph::build(std::move(tasks), {}, &g.store);
        EXPECT_THROW(graph.run({}), graph::FieldAccessError) << (declareAsRead ? "write through a read" : "undeclared read");
    }
}

TEST(FieldAccess, OutsideAnyTaskAndInAStoreThatDoesNotCheckAccessIsFree) {
    TwoFieldGraph g;
    g.b.write()[2] = 1.0;   // set-up code, no task running
    g.store.setChecking(false);
    std::vector<graph::Task> tasks;
    tasks.push_back(g.task("test.writer", {}, {"test.a"}, [&](const auto&) { g.b.write()[0] = 2.0; }));
    graph::TaskGraph graph = graph::TaskGraph::build(std::move(tasks), {}, &g.store);
    EXPECT_NO_THROW(graph.run({}));
    EXPECT_EQ(g.b.values()[0], 2.0);
}

TEST(FieldStoreCheckpoint, RestoresCarriedFieldsAndRefusesAnotherSet) {
    auto make = [](graph::FieldStore& store, bool withExtra) {
        auto mass = store.declare<double>(parcelSpec("test.mass"), 0, 0.0);
        store.declare<Vec3>(parcelSpec("test.velocity"), 0, Vec3::Zero());
        graph::FieldSpec scratch = parcelSpec("test.scratch");
        scratch.checkpointed = false;
        store.declare<double>(scratch, 0, 5.0);
        if (withExtra) store.declare<std::int32_t>(parcelSpec("test.extra"), 0, 0);
        return mass;
    };
    graph::FieldStore saved;
    auto savedMass = make(saved, false);
    saved.appendParcels(3);
    for (std::size_t i = 0; i < 3; ++i) savedMass.values()[i] = 0.25 * static_cast<double>(i + 1);
    std::stringstream bytes;
    saved.saveCheckpoint(bytes);

    graph::FieldStore restored;
    auto restoredMass = make(restored, false);
    restored.appendParcels(1);
    restored.loadCheckpoint(bytes);
    EXPECT_EQ(restored.parcelCount(), 3u);
    EXPECT_EQ(restoredMass.values(), savedMass.values());
    EXPECT_EQ(restored.entries(*restored.find("test.scratch")), 3u) << "a scratch column follows the count";

    graph::FieldStore other;
    make(other, true);
    std::stringstream again;
    saved.saveCheckpoint(again);
    try {
        other.loadCheckpoint(again);
        FAIL() << "a checkpoint without test.extra was accepted";
    } catch (const std::runtime_error& error) {
        EXPECT_THAT(error.what(), HasSubstr("'test.extra'"));
    }
}

namespace {
std::vector<std::string> fieldNames(const std::string& caseName) {
    const CaseParams params = io::loadConfig(std::string(CGDEM_SOURCE_DIR) + "/cases/" + caseName);
    graph::Simulation simulation(params, io::loadCaseMesh(params));
    std::vector<std::string> names;
    const graph::FieldStore& store = simulation.state().fields;
    for (int id = 0; id < store.size(); ++id) names.push_back(store.spec(id).name);
    return names;
}
bool anyStartsWith(const std::vector<std::string>& names, const std::string& prefix) {
    return std::any_of(names.begin(), names.end(), [&](const std::string& n) { return n.rfind(prefix, 0) == 0; });
}
} // namespace

TEST(SceneFields, EachSceneDeclaresTheFieldsOfItsEffectsOnly) {
    const auto demo = fieldNames("demo");
    EXPECT_TRUE(anyStartsWith(demo, "dem.position"));
    EXPECT_TRUE(anyStartsWith(demo, "coupling.drag_force"));
    const auto settle = fieldNames("settle_rect_bed");   // pure DEM
    EXPECT_TRUE(anyStartsWith(settle, "dem.velocity"));
    EXPECT_FALSE(anyStartsWith(settle, "coupling.")) << "a pure DEM scene has no gas forces on its parcels";
    const auto duct = fieldNames("duct");   // pure gas
    EXPECT_FALSE(anyStartsWith(duct, "dem.")) << "a pure gas scene has no parcel column";
}
