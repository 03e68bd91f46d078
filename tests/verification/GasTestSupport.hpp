#pragma once
// Shared set-up of the gas verification tests: an in-memory box mesh with named sides and a solver with
// the boundary conditions given by side name.
#include <map>
#include <memory>
#include <string>

#include "engine/gas/GasSolver.hpp"
#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"

namespace cgdem::gas::test {

inline std::shared_ptr<const mesh::Mesh> boxMesh(const mesh::BoxSpec& spec) {
    return std::make_shared<const mesh::Mesh>(mesh::buildMesh(mesh::makeBoxMesh(spec)));
}

inline BoundaryParams boundaryOf(const std::string& name, BoundaryKind type) {
    BoundaryParams b;
    b.name = name;
    b.type = type;
    return b;
}

// conditions: patch name -> BoundaryParams (name is filled in).
inline GasSolver makeSolver(std::shared_ptr<const mesh::Mesh> mesh, const GasSettings& settings,
                            std::map<std::string, BoundaryParams> conditions) {
    std::vector<BoundaryParams> list;
    for (auto& [name, condition] : conditions) {
        condition.name = name;
        list.push_back(condition);
    }
    GasBoundary boundary = GasBoundary::fromParams(*mesh, list, settings.density, "test");
    return GasSolver(std::move(mesh), settings, std::move(boundary));
}

inline double maxSpeed(const GasState& state) { return state.velocity.rowwise().norm().maxCoeff(); }

} // namespace cgdem::gas::test
