// Turbulence is an effect a scene calls for: the real duct scene, laminar, has no turbulence node in its
// task graph and no k / dissipation arrays, output fields or checkpoint section; the same scene with
// gas.turbulence = "realizable_k_epsilon" has a gas.turbulence_step node after the PISO step (which reads
// the previous step's turbulent viscosity), the three output fields and the checkpoint section. An
// unknown model is refused with a message naming the key and the valid models.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "engine/gas/GasSettings.hpp"
#include "engine/gas/GasSolver.hpp"
#include "engine/graph/Simulation.hpp"
#include "io/CaseMesh.hpp"
#include "io/Config.hpp"
#include "mesh/InputError.hpp"

using namespace cgdem;

namespace {

CaseParams ductParams(TurbulenceModel turbulence) {
    CaseParams params = io::loadConfig(std::filesystem::path(CGDEM_SOURCE_DIR) / "cases/duct");
    params.mesh.size = 0.004;   // 1250 cells: the scene, not the flow, is under test
    params.gas->turbulence = turbulence;
    return params;
}

bool hasTask(const graph::TaskGraph& graph, const std::string& name) {
    return std::any_of(graph.tasks().begin(), graph.tasks().end(), [&](const graph::Task& t) { return t.name == name; });
}

bool hasCellField(const graph::SimulationState& state, const std::string& name) {
    return std::any_of(state.cellFields.begin(), state.cellFields.end(), [&](const auto& f) { return f.name == name; });
}

bool hasCheckpointSection(const graph::SimulationState& state, const std::string& name) {
    return std::any_of(state.checkpointSections.begin(), state.checkpointSections.end(),
                       [&](const auto& s) { return s.name == name; });
}

} // namespace

TEST(GasTurbulenceScene, LaminarSceneHasNoTurbulenceNodeOrArrays) {
    const CaseParams params = ductParams(TurbulenceModel::Laminar);
    graph::Simulation simulation(params, io::loadCaseMesh(params));
    const graph::TaskGraph& outer = simulation.graph().outer();
    EXPECT_TRUE(hasTask(outer, "gas.piso_step"));
    for (const auto& task : outer.tasks()) EXPECT_THAT(task.name, ::testing::Not(::testing::HasSubstr("turbulence")));
    const graph::SimulationState& state = simulation.state();
    for (const char* field : {"k", "dissipation", "turbulent_viscosity"}) EXPECT_FALSE(hasCellField(state, field)) << field;
    EXPECT_FALSE(hasCheckpointSection(state, "gas.turbulence"));
    gas::GasSolver* const* solver = state.find<gas::GasSolver*>();
    ASSERT_NE(solver, nullptr);
    EXPECT_EQ((*solver)->turbulence(), nullptr) << "a laminar gas allocates no k or dissipation arrays";
}

TEST(GasTurbulenceScene, RealizableKEpsilonSceneHasItsNodeFieldsAndCheckpoint) {
    const CaseParams laminarParams = ductParams(TurbulenceModel::Laminar);
    graph::Simulation laminar(laminarParams, io::loadCaseMesh(laminarParams));
    const CaseParams params = ductParams(TurbulenceModel::RealizableKEpsilon);
    graph::Simulation simulation(params, io::loadCaseMesh(params));
    const graph::TaskGraph& outer = simulation.graph().outer();
    ASSERT_TRUE(hasTask(outer, "gas.turbulence_step"));
    int piso = -1, turbulence = -1;
    for (int t = 0; t < static_cast<int>(outer.tasks().size()); ++t) {
        if (outer.tasks()[t].name == "gas.piso_step") piso = t;
        if (outer.tasks()[t].name == "gas.turbulence_step") turbulence = t;
    }
    bool pisoBeforeTurbulence = false;
    for (const graph::Edge& e : outer.edges()) pisoBeforeTurbulence |= e.from == piso && e.to == turbulence;
    EXPECT_TRUE(pisoBeforeTurbulence) << outer.describe();
    const graph::SimulationState& state = simulation.state();
    for (const char* field : {"k", "dissipation", "turbulent_viscosity"}) EXPECT_TRUE(hasCellField(state, field)) << field;
    EXPECT_TRUE(hasCheckpointSection(state, "gas.turbulence"));
    gas::GasSolver* const* solver = state.find<gas::GasSolver*>();
    ASSERT_NE(solver, nullptr);
    ASSERT_NE((*solver)->turbulence(), nullptr);
    const long cells = simulation.state().mesh->nCells();
    EXPECT_EQ((*solver)->turbulence()->fields().k.size(), cells);
    // The turbulence arrays are counted in the gas memory: 3 cell fields and a face field at least.
    gas::GasSolver* const* laminarSolver = laminar.state().find<gas::GasSolver*>();
    EXPECT_GE((*solver)->memoryBytes(), (*laminarSolver)->memoryBytes() + sizeof(double) * 3 * cells);
}

TEST(GasTurbulenceScene, UnknownModelIsRefusedNamingTheValidOnes) {
    // The choice is an enum: an unknown name stops where the config is read, which names the key, the name and
    // the valid ones.
    try {
        (void)io::loadConfig(std::filesystem::path(CGDEM_SOURCE_DIR) / "cases/duct", {"gas.turbulence=les"});
        FAIL() << "no error";
    } catch (const InputError& error) {
        EXPECT_THAT(error.what(), ::testing::HasSubstr("gas.turbulence"));
        EXPECT_THAT(error.what(), ::testing::HasSubstr("les"));
        EXPECT_THAT(error.what(), ::testing::HasSubstr("realizable_k_epsilon"));
    }
    GasParams gas;
    gas.turbulence = TurbulenceModel::RealizableKEpsilon;
    EXPECT_EQ(gas::GasSettings::fromParams(gas, {0, 0, -9.81}, "case.toml").turbulence, gas::TurbulenceModel::RealizableKEpsilon);
}
