#pragma once
// Per-face geometry of the two-point gradient with over-relaxed non-orthogonal correction (Jasak 1996, PhD
// thesis, §3.3.1.3): S = Delta + k with Delta = d |S|^2 / (d . S) parallel to the centre-to-centre vector
// d, so (grad phi)_f . S = |S|^2/(d . S) (phi_N - phi_P) + k . (grad phi)_f, the first part implicit and
// the second deferred. For a boundary face d runs from the owner centre to the face centre.
#include <vector>

#include "engine/gas/CellFields.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::gas {

struct FaceDeltas {
    std::vector<Vec3> delta;             // d [m]
    std::vector<double> orthogonal;      // |S|^2 / (d . S) [m]
    std::vector<Vec3> correction;        // k = S - orthogonal d [m^2]
    // Skewness of each internal face: x_f - x_f', with x_f' = w x_P + (1 - w) x_N the point where linear
    // interpolation between the cell centres is exact [m]. Empty when no face is skewed (hexahedra, the
    // prisms of a split hexahedron): then there is nothing to correct and nothing is stored.
    std::vector<Vec3> skew;

    static FaceDeltas fromMesh(const mesh::Mesh& mesh);
    std::size_t memoryBytes() const;
};

} // namespace cgdem::gas
