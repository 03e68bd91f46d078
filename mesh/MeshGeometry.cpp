#include "mesh/MeshGeometry.hpp"

#include <Eigen/LU>

#include <array>
#include <cmath>

#include <tbb/parallel_for.h>

namespace cgdem::mesh {

FaceGeometry faceGeometry(std::span<const Vec3> points) {
    const std::size_t n = points.size();
    if (n == 3) {
        return {(points[0] + points[1] + points[2]) / 3.0, 0.5 * (points[1] - points[0]).cross(points[2] - points[0])};
    }
    Vec3 estimate = Vec3::Zero();
    for (const Vec3& p : points) estimate += p;
    estimate /= static_cast<double>(n);
    // Triangles fanned about the point average; centroid weighted by each triangle's area projected on the
    // face normal, so a warped face gets the centre that makes its area vectors close exactly.
    Vec3 area = Vec3::Zero();
    std::array<Vec3, 8> triAreas;
    std::array<Vec3, 8> triCentres;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& a = points[i];
        const Vec3& b = points[(i + 1) % n];
        triAreas[i] = 0.5 * (b - a).cross(estimate - a);
        triCentres[i] = (a + b + estimate) / 3.0;
        area += triAreas[i];
    }
    const double areaNorm = area.norm();
    if (areaNorm <= 0.0) return {estimate, area};
    const Vec3 normal = area / areaNorm;
    Vec3 weightedCentre = Vec3::Zero();
    double weightSum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double weight = std::abs(triAreas[i].dot(normal));
        weightedCentre += weight * triCentres[i];
        weightSum += weight;
    }
    return {weightSum > 0.0 ? Vec3(weightedCentre / weightSum) : estimate, area};
}

Eigen::Matrix3d faceNormalTensor(std::span<const Vec3> areas) {
    Eigen::Matrix3d tensor = Eigen::Matrix3d::Zero();
    for (const Vec3& area : areas) {
        const double magnitude = area.norm();
        if (magnitude > 0.0) tensor += area * area.transpose() / magnitude;
    }
    return tensor;
}

double faceNormalSpread(const Eigen::Matrix3d& tensor) {
    const double scale = tensor.trace() / 3.0;
    if (!(scale > 0.0)) return 0.0;
    const double spread = tensor.determinant() / (scale * scale * scale);
    return std::isfinite(spread) ? spread : 0.0;
}

double cellClosureError(const Mesh& mesh, Index cell) {
    Vec3 sum = Vec3::Zero();
    double magnitude = 0.0;
    for (Index k = mesh.cellFaceOffsets[cell]; k < mesh.cellFaceOffsets[cell + 1]; ++k) {
        const Index f = mesh.cellFaces[k];
        sum += (mesh.owner[f] == cell ? 1.0 : -1.0) * mesh.faceAreas[f];
        magnitude += mesh.faceAreas[f].norm();
    }
    return magnitude > 0.0 ? sum.norm() / magnitude : 0.0;
}

void computeGeometry(Mesh& mesh) {
    const Index nFaces = mesh.nFaces();
    const Index nCells = mesh.nCells();
    mesh.faceAreas.assign(nFaces, Vec3::Zero());
    mesh.faceCentres.assign(nFaces, Vec3::Zero());
    tbb::parallel_for(tbb::blocked_range<Index>(0, nFaces), [&](const tbb::blocked_range<Index>& range) {
        std::array<Vec3, 8> pts;
        for (Index f = range.begin(); f < range.end(); ++f) {
            const Index begin = mesh.facePointOffsets[f];
            const Index count = mesh.facePointOffsets[f + 1] - begin;
            for (Index i = 0; i < count; ++i) pts[i] = mesh.points[mesh.facePoints[begin + i]];
            const FaceGeometry g = faceGeometry(std::span<const Vec3>(pts.data(), static_cast<std::size_t>(count)));
            mesh.faceCentres[f] = g.centre;
            mesh.faceAreas[f] = g.area;
        }
    });

    mesh.cellVolumes.assign(nCells, 0.0);
    mesh.cellCentres.assign(nCells, Vec3::Zero());
    tbb::parallel_for(tbb::blocked_range<Index>(0, nCells), [&](const tbb::blocked_range<Index>& range) {
        for (Index c = range.begin(); c < range.end(); ++c) {
            const Index begin = mesh.cellFaceOffsets[c];
            const Index end = mesh.cellFaceOffsets[c + 1];
            Vec3 estimate = Vec3::Zero();
            for (Index k = begin; k < end; ++k) estimate += mesh.faceCentres[mesh.cellFaces[k]];
            estimate /= static_cast<double>(end - begin);
            // Tetrahedra from the estimated centre to each triangle of each face's fan (the same fan that
            // defines the face area), so volumes and first moments add up exactly over the mesh even with
            // warped faces.
            double volume = 0.0;
            Vec3 moment = Vec3::Zero();
            for (Index k = begin; k < end; ++k) {
                const Index f = mesh.cellFaces[k];
                const double sign = mesh.owner[f] == c ? 1.0 : -1.0;
                const Index fb = mesh.facePointOffsets[f];
                const Index count = mesh.facePointOffsets[f + 1] - fb;
                auto addTet = [&](const Vec3& a, const Vec3& b, const Vec3& e) {
                    const double tetVolume = sign * (a - estimate).dot((b - estimate).cross(e - estimate)) / 6.0;
                    volume += tetVolume;
                    moment += tetVolume * 0.25 * (estimate + a + b + e);
                };
                if (count == 3) {
                    addTet(mesh.points[mesh.facePoints[fb]], mesh.points[mesh.facePoints[fb + 1]], mesh.points[mesh.facePoints[fb + 2]]);
                    continue;
                }
                Vec3 faceEstimate = Vec3::Zero();
                for (Index i = 0; i < count; ++i) faceEstimate += mesh.points[mesh.facePoints[fb + i]];
                faceEstimate /= static_cast<double>(count);
                for (Index i = 0; i < count; ++i)
                    addTet(mesh.points[mesh.facePoints[fb + i]], mesh.points[mesh.facePoints[fb + (i + 1) % count]], faceEstimate);
            }
            mesh.cellVolumes[c] = volume;
            mesh.cellCentres[c] = std::abs(volume) > 0.0 ? Vec3(moment / volume) : estimate;
        }
    });

    // Linear interpolation weight of the owner value (distances projected on the face normal).
    mesh.faceWeights.assign(nFaces, 1.0);
    tbb::parallel_for(tbb::blocked_range<Index>(0, mesh.nInternalFaces), [&](const tbb::blocked_range<Index>& range) {
        for (Index f = range.begin(); f < range.end(); ++f) {
            const Vec3& area = mesh.faceAreas[f];
            const double ownerDistance = std::abs(area.dot(mesh.faceCentres[f] - mesh.cellCentres[mesh.owner[f]]));
            const double neighbourDistance = std::abs(area.dot(mesh.cellCentres[mesh.neighbour[f]] - mesh.faceCentres[f]));
            const double total = ownerDistance + neighbourDistance;
            mesh.faceWeights[f] = total > 0.0 ? neighbourDistance / total : 0.5;
        }
    });
}

} // namespace cgdem::mesh
