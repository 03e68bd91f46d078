#pragma once
// Shared set-up of the coupling tests: box meshes, parcels placed by hand, and a CouplingSystem on them.
#include <memory>
#include <random>

#include "engine/coupling/CouplingSystem.hpp"
#include "engine/dem/ParcelArrays.hpp"
#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"
#include "mesh/PointLocator.hpp"

namespace cgdem::coupling::test {

inline std::shared_ptr<const mesh::Mesh> box(const mesh::Vec3& lower, const mesh::Vec3& upper, std::array<int, 3> cells,
                                             mesh::CellType type = mesh::CellType::Hexa) {
    mesh::BoxSpec spec;
    spec.lower = lower;
    spec.upper = upper;
    spec.cells = cells;
    spec.type = type;
    return std::make_shared<const mesh::Mesh>(mesh::buildMesh(mesh::makeBoxMesh(spec)));
}

// A mesh, its locator and a coupling system on it (members in construction order).
struct Rig {
    std::shared_ptr<const mesh::Mesh> mesh;
    mesh::PointLocator locator;
    CouplingSystem coupling;
    Rig(std::shared_ptr<const mesh::Mesh> m, CouplingSettings settings)
        : mesh(m), locator(*m), coupling(std::move(settings), m, locator) {}

    // Locates every parcel (what dem.locate does each step).
    void locate(dem::ParcelArrays& parcels) const {
        for (std::size_t i = 0; i < parcels.size(); ++i) parcels.cell[i] = locator.locate(parcels.position[i]);
    }
};

inline void addParcel(dem::ParcelArrays& parcels, const mesh::Vec3& x, double d0, double l, double density,
                      const mesh::Vec3& v = mesh::Vec3::Zero()) {
    const double r = 0.5 * l * d0;
    parcels.add(x, v, r, density * 4.0 / 3.0 * M_PI * r * r * r, d0, l, 0, static_cast<dem::ParcelId>(parcels.size()));
}

} // namespace cgdem::coupling::test
