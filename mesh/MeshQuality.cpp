#include "mesh/MeshQuality.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <tbb/parallel_for.h>

namespace cgdem::mesh {

MeshQuality computeQuality(const Mesh& mesh) {
    MeshQuality q;
    const Index nFaces = mesh.nFaces(), nCells = mesh.nCells();
    q.faceNonOrthogonality.assign(nFaces, 0.0);
    q.faceSkewness.assign(nFaces, 0.0);
    tbb::parallel_for(Index(0), nFaces, [&](Index f) {
        const Vec3& area = mesh.faceAreas[f];
        const Vec3& ownerCentre = mesh.cellCentres[mesh.owner[f]];
        // Boundary faces use the owner-to-face vector, as checkMesh does.
        const Vec3 other = mesh.isInternal(f) ? mesh.cellCentres[mesh.neighbour[f]] : mesh.faceCentres[f];
        const Vec3 d = other - ownerCentre;
        const double cosine = std::clamp(d.dot(area) / (d.norm() * area.norm() + 1e-300), -1.0, 1.0);
        q.faceNonOrthogonality[f] = std::acos(cosine) * 180.0 / std::numbers::pi;
        if (mesh.isInternal(f)) {
            // Where the line between the centres meets the face plane.
            const double t = area.dot(mesh.faceCentres[f] - ownerCentre) / (area.dot(d) + 1e-300);
            const Vec3 intersection = ownerCentre + t * d;
            q.faceSkewness[f] = (mesh.faceCentres[f] - intersection).norm() / (d.norm() + 1e-300);
        }
    });
    q.cellAspectRatio.assign(nCells, 0.0);
    q.cellNonOrthogonality.assign(nCells, 0.0);
    tbb::parallel_for(Index(0), nCells, [&](Index c) {
        double areaSum = 0.0, worst = 0.0;
        for (Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) {
            const Index f = mesh.cellFaces[k];
            areaSum += mesh.faceAreas[f].norm();
            if (mesh.isInternal(f)) worst = std::max(worst, q.faceNonOrthogonality[f]);
        }
        q.cellAspectRatio[c] = areaSum / 6.0 / std::pow(mesh.cellVolumes[c], 2.0 / 3.0);
        q.cellNonOrthogonality[c] = worst;
    });
    double sum = 0.0;
    for (Index f = 0; f < mesh.nInternalFaces; ++f) {
        q.maxNonOrthogonality = std::max(q.maxNonOrthogonality, q.faceNonOrthogonality[f]);
        q.maxSkewness = std::max(q.maxSkewness, q.faceSkewness[f]);
        sum += q.faceNonOrthogonality[f];
    }
    q.meanNonOrthogonality = mesh.nInternalFaces > 0 ? sum / mesh.nInternalFaces : 0.0;
    for (double a : q.cellAspectRatio) q.maxAspectRatio = std::max(q.maxAspectRatio, a);
    if (nCells > 0) {
        auto [lo, hi] = std::minmax_element(mesh.cellVolumes.begin(), mesh.cellVolumes.end());
        q.minVolume = *lo;
        q.maxVolume = *hi;
    }
    return q;
}

} // namespace cgdem::mesh
