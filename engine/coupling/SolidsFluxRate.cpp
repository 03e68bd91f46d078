#include "engine/coupling/SolidsFluxRate.hpp"

#include <cmath>

#include <tbb/parallel_for.h>

namespace cgdem::coupling {

std::vector<mesh::Vec3> cellSolidsFlux(std::size_t cellCount, const dem::ParcelArrays& parcels) {
    std::vector<mesh::Vec3> flux(cellCount, mesh::Vec3::Zero());
    for (std::size_t i = 0; i < parcels.size(); ++i) {
        const std::int32_t c = parcels.cell[i];
        if (c < 0) continue;
        const double r = parcels.radius[i];
        flux[static_cast<std::size_t>(c)] += (4.0 / 3.0 * M_PI * r * r * r) * parcels.velocity[i];
    }
    return flux;
}

std::vector<double> voidageVolumeRate(const mesh::Mesh& mesh, const std::vector<mesh::Vec3>& solidsFlux) {
    const std::size_t nCells = static_cast<std::size_t>(mesh.nCells());
    // (φ_s v_s)_f · S_f on internal faces, from the cells' (φ_s v_s) = Σ V_i v_i / V_k.
    std::vector<double> faceFlux(static_cast<std::size_t>(mesh.nInternalFaces));
    tbb::parallel_for(mesh::Index(0), mesh.nInternalFaces, [&](mesh::Index f) {
        const mesh::Index owner = mesh.owner[f], neighbour = mesh.neighbour[f];
        const double w = mesh.faceWeights[f];
        const mesh::Vec3 face = w * solidsFlux[owner] / mesh.cellVolumes[owner] +
                                (1.0 - w) * solidsFlux[neighbour] / mesh.cellVolumes[neighbour];
        faceFlux[static_cast<std::size_t>(f)] = face.dot(mesh.faceAreas[f]);
    });
    std::vector<double> rate(nCells, 0.0);
    tbb::parallel_for(std::size_t(0), nCells, [&](std::size_t c) {
        double sum = 0.0;   // in the cell's fixed face order: thread-independent
        for (mesh::Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) {
            const mesh::Index f = mesh.cellFaces[k];
            if (!mesh.isInternal(f)) continue;
            sum += mesh.owner[f] == static_cast<mesh::Index>(c) ? faceFlux[f] : -faceFlux[f];
        }
        rate[c] = sum;
    });
    return rate;
}

} // namespace cgdem::coupling
