#include "mesh/WallSurface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "mesh/InputError.hpp"

namespace cgdem::mesh {

WallSurface::WallSurface(const Mesh& mesh, const std::vector<std::string>& names) : patchNames(names) {
    if (names.empty()) throw InputError(fmt::format("{}: wall surface: expected at least one patch name", mesh.source));
    for (const std::string& name : names) {
        const int patch = mesh.findPatch(name);
        if (patch < 0) {
            std::string known;
            for (const Patch& p : mesh.patches) known += (known.empty() ? "" : ", ") + p.name;
            throw InputError(fmt::format("{}: wall patch '{}' does not exist; the mesh has: {}", mesh.source, name, known));
        }
        if (std::find(meshPatches.begin(), meshPatches.end(), patch) != meshPatches.end())
            throw InputError(fmt::format("{}: wall patch '{}' is listed twice", mesh.source, name));
        meshPatches.push_back(patch);
    }

    // Vertices: the used mesh points in ascending order, then one centre per quadrilateral.
    std::vector<Index> vertexOfPoint(mesh.nPoints(), -1);
    for (int patch : meshPatches) {
        const Patch& p = mesh.patches[patch];
        for (Index f = p.start; f < p.start + p.size; ++f)
            for (Index k = mesh.facePointOffsets[f]; k < mesh.facePointOffsets[f + 1]; ++k) vertexOfPoint[mesh.facePoints[k]] = 0;
    }
    for (Index point = 0; point < mesh.nPoints(); ++point)
        if (vertexOfPoint[point] == 0) {
            vertexOfPoint[point] = static_cast<Index>(vertices.size());
            vertices.push_back(mesh.points[point]);
            vertexMeshPoint.push_back(point);
        }

    for (std::size_t n = 0; n < meshPatches.size(); ++n) {
        const Patch& p = mesh.patches[meshPatches[n]];
        for (Index f = p.start; f < p.start + p.size; ++f) {
            const Index begin = mesh.facePointOffsets[f];
            const Index count = mesh.facePointOffsets[f + 1] - begin;
            auto vertexAt = [&](Index i) { return vertexOfPoint[mesh.facePoints[begin + i % count]]; };
            // Face points turn right-handed about the outward area vector; reversed, about the inward normal.
            auto addTriangle = [&](Index a, Index b, Index c) {
                triangleVertices.push_back({c, b, a});
                trianglePatch.push_back(static_cast<int>(n));
                triangleFace.push_back(f);
            };
            if (count == 3) {
                addTriangle(vertexAt(0), vertexAt(1), vertexAt(2));
                continue;
            }
            Vec3 centre = Vec3::Zero();
            for (Index i = 0; i < count; ++i) centre += mesh.points[mesh.facePoints[begin + i]];
            centre /= static_cast<double>(count);   // the fan centre of MeshGeometry
            const Index centreVertex = static_cast<Index>(vertices.size());
            vertices.push_back(centre);
            vertexMeshPoint.push_back(-1);
            for (Index i = 0; i < count; ++i) addTriangle(vertexAt(i), vertexAt(i + 1), centreVertex);
        }
    }

    const Index nTri = nTriangles();
    triangleNormals.resize(nTri);
    triangleAreas.resize(nTri);
    tbb::parallel_for(Index(0), nTri, [&](Index t) {
        const auto& v = triangleVertices[t];
        const Vec3 doubleArea = (vertices[v[1]] - vertices[v[0]]).cross(vertices[v[2]] - vertices[v[0]]);
        const double norm = doubleArea.norm();
        triangleAreas[t] = 0.5 * norm;
        triangleNormals[t] = norm > 0.0 ? Vec3(doubleArea / norm) : Vec3::Zero();
    });

    // Vertex -> triangles (ascending by construction of the counting fill).
    const Index nVert = nVertices();
    vertexTriangleOffsets.assign(nVert + 1, 0);
    for (const auto& v : triangleVertices)
        for (Index q : v) ++vertexTriangleOffsets[q + 1];
    for (Index q = 0; q < nVert; ++q) vertexTriangleOffsets[q + 1] += vertexTriangleOffsets[q];
    vertexTriangles.resize(vertexTriangleOffsets[nVert]);
    {
        std::vector<Index> fill(vertexTriangleOffsets.begin(), vertexTriangleOffsets.end() - 1);
        for (Index t = 0; t < nTri; ++t)
            for (Index q : triangleVertices[t]) vertexTriangles[fill[q]++] = t;
    }

    // Unique edges from the sorted (lower, upper, triangle) half-edges.
    struct HalfEdge { Index lower, upper, triangle; };
    std::vector<HalfEdge> halfEdges;
    halfEdges.reserve(3 * static_cast<std::size_t>(nTri));
    for (Index t = 0; t < nTri; ++t)
        for (int i = 0; i < 3; ++i) {
            const Index a = triangleVertices[t][i], b = triangleVertices[t][(i + 1) % 3];
            halfEdges.push_back({std::min(a, b), std::max(a, b), t});
        }
    std::sort(halfEdges.begin(), halfEdges.end(), [](const HalfEdge& x, const HalfEdge& y) {
        return x.lower != y.lower ? x.lower < y.lower : x.upper != y.upper ? x.upper < y.upper : x.triangle < y.triangle;
    });
    for (std::size_t i = 0; i < halfEdges.size();) {
        std::size_t j = i + 1;
        while (j < halfEdges.size() && halfEdges[j].lower == halfEdges[i].lower && halfEdges[j].upper == halfEdges[i].upper) ++j;
        if (j - i > 2) {
            const Vec3 at = 0.5 * (vertices[halfEdges[i].lower] + vertices[halfEdges[i].upper]);
            throw InputError(fmt::format("{}: wall surface: non-manifold edge shared by {} triangles at ({:.6g}, {:.6g}, {:.6g})",
                                         mesh.source, j - i, at.x(), at.y(), at.z()));
        }
        edgeVertices.push_back({halfEdges[i].lower, halfEdges[i].upper});
        edgeTriangles.push_back({halfEdges[i].triangle, j - i == 2 ? halfEdges[i + 1].triangle : -1});
        i = j;
    }
    edgeKinds.resize(edgeVertices.size());
    tbb::parallel_for(Index(0), nEdges(), [&](Index e) {
        const auto [first, second] = edgeTriangles[e];
        if (second < 0) { edgeKinds[e] = EdgeKind::Open; return; }
        const Vec3& n1 = triangleNormals[first];
        const Vec3& n2 = triangleNormals[second];
        const double angle = std::atan2(n1.cross(n2).norm(), n1.dot(n2));
        if (angle <= kCreaseAngle) { edgeKinds[e] = EdgeKind::Flat; return; }
        // The second triangle rises above the first one's inward side: the domain sees a valley.
        Index apex = triangleVertices[second][0];
        for (Index q : triangleVertices[second])
            if (q != edgeVertices[e][0] && q != edgeVertices[e][1]) apex = q;
        const double rise = (vertices[apex] - vertices[edgeVertices[e][0]]).dot(n1);
        edgeKinds[e] = rise > 0.0 ? EdgeKind::Concave : EdgeKind::Convex;
    });

    buildGrid();
}

void WallSurface::buildGrid() {
    const Index nTri = nTriangles();
    triangleLower_.resize(nTri);
    triangleUpper_.resize(nTri);
    Vec3 lower = Vec3::Constant(std::numeric_limits<double>::infinity()), upper = -lower;
    double meanSize = 0.0;
    for (Index t = 0; t < nTri; ++t) {
        const auto& v = triangleVertices[t];
        triangleLower_[t] = vertices[v[0]].cwiseMin(vertices[v[1]]).cwiseMin(vertices[v[2]]);
        triangleUpper_[t] = vertices[v[0]].cwiseMax(vertices[v[1]]).cwiseMax(vertices[v[2]]);
        lower = lower.cwiseMin(triangleLower_[t]);
        upper = upper.cwiseMax(triangleUpper_[t]);
        meanSize += (triangleUpper_[t] - triangleLower_[t]).maxCoeff();
    }
    if (nTri == 0) lower = upper = Vec3::Zero();
    meanSize /= std::max<Index>(nTri, 1);
    const Vec3 extent = (upper - lower).cwiseMax(Vec3::Constant(1e-300));
    // Bins about two triangles across, at most 2^22 of them (a surface fills few bins of a 3-D grid).
    double binSize = std::max(2.0 * meanSize, extent.maxCoeff() * 1e-6);
    for (int attempt = 0; attempt < 200; ++attempt) {
        double total = 1.0;
        for (int axis = 0; axis < 3; ++axis) {
            bins_[axis] = static_cast<int>(std::clamp(std::ceil(extent[axis] / binSize), 1.0, 1e6));
            total *= bins_[axis];
        }
        if (total <= 4194304.0) break;
        binSize *= 1.25;
    }
    gridLower_ = lower;
    for (int axis = 0; axis < 3; ++axis) inverseBinSize_[axis] = bins_[axis] / extent[axis];

    const Index nBins = bins_[0] * bins_[1] * bins_[2];
    binOffsets_.assign(nBins + 1, 0);
    auto forEachBin = [&](Index t, auto&& visit) {
        const auto lo = binOf(triangleLower_[t]), hi = binOf(triangleUpper_[t]);
        for (int k = lo[2]; k <= hi[2]; ++k)
            for (int j = lo[1]; j <= hi[1]; ++j)
                for (int i = lo[0]; i <= hi[0]; ++i) visit((k * bins_[1] + j) * bins_[0] + i);
    };
    for (Index t = 0; t < nTri; ++t) forEachBin(t, [&](Index b) { ++binOffsets_[b + 1]; });
    for (Index b = 0; b < nBins; ++b) binOffsets_[b + 1] += binOffsets_[b];
    binTriangles_.resize(binOffsets_[nBins]);
    std::vector<Index> fill(binOffsets_.begin(), binOffsets_.end() - 1);
    for (Index t = 0; t < nTri; ++t) forEachBin(t, [&](Index b) { binTriangles_[fill[b]++] = t; });
}

std::array<int, 3> WallSurface::binOf(const Vec3& x) const {
    std::array<int, 3> bin;
    for (int axis = 0; axis < 3; ++axis) {
        const double t = std::floor((x[axis] - gridLower_[axis]) * inverseBinSize_[axis]);
        bin[axis] = static_cast<int>(std::clamp(std::isnan(t) ? 0.0 : t, 0.0, static_cast<double>(bins_[axis] - 1)));
    }
    return bin;
}

void WallSurface::query(const Vec3& centre, double radius, std::vector<Index>& triangles) const {
    triangles.clear();
    const Vec3 lower = centre.array() - radius, upper = centre.array() + radius;
    const auto lo = binOf(lower), hi = binOf(upper);
    for (int k = lo[2]; k <= hi[2]; ++k)
        for (int j = lo[1]; j <= hi[1]; ++j)
            for (int i = lo[0]; i <= hi[0]; ++i) {
                const Index b = (k * bins_[1] + j) * bins_[0] + i;
                for (Index q = binOffsets_[b]; q < binOffsets_[b + 1]; ++q) {
                    const Index t = binTriangles_[q];
                    if ((triangleLower_[t].array() <= upper.array()).all() && (triangleUpper_[t].array() >= lower.array()).all())
                        triangles.push_back(t);
                }
            }
    std::sort(triangles.begin(), triangles.end());
    triangles.erase(std::unique(triangles.begin(), triangles.end()), triangles.end());
}

} // namespace cgdem::mesh
