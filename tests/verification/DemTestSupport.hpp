#pragma once
// Shared set-up of the DEM verification tests (a header: the test glob compiles only .cpp files).
#include <memory>

#include "engine/dem/DemSystem.hpp"
#include "engine/dem/WallContacts.hpp"
#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"
#include "mesh/WallSurface.hpp"

namespace cgdem::dem::demtest {

// Glass-like material with no gravity, every contact property given explicitly.
inline DemSettings baseSettings(const std::string& model, double restitution, double friction = 0.0) {
    DemSettings s;
    s.gravity = Vec3::Zero();
    s.contactModel = model;
    s.coarseGraining.restitution = restitution;
    s.density = 2500.0;
    s.youngsModulus = 1e7;
    s.poissonRatio = 0.3;
    s.friction = friction;
    s.rotation = true;
    return s;
}

// Walls of all six sides of a box mesh.
struct BoxWalls {
    std::shared_ptr<const mesh::Mesh> mesh;
    std::shared_ptr<const mesh::WallSurface> surface;
};
inline BoxWalls makeBoxWalls(const Vec3& lower, const Vec3& upper, std::array<int, 3> cells = {2, 2, 2}) {
    mesh::BoxSpec spec;
    spec.lower = lower;
    spec.upper = upper;
    spec.cells = cells;
    BoxWalls walls;
    walls.mesh = std::make_shared<const mesh::Mesh>(mesh::buildMesh(mesh::makeBoxMesh(spec)));
    walls.surface = std::make_shared<const mesh::WallSurface>(
        *walls.mesh, std::vector<std::string>{"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"});
    return walls;
}

} // namespace cgdem::dem::demtest
