#include "mesh/MeshBuilder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "mesh/CellShapes.hpp"
#include "mesh/InputError.hpp"
#include "mesh/MeshGeometry.hpp"

namespace cgdem::mesh {
namespace {

// Sorted point indices of a face (padded with -1): equal for the two sides of a shared face.
using FaceKey = std::array<Index, 4>;

FaceKey makeKey(const Index* pts, int n) {
    FaceKey key{-1, -1, -1, -1};
    // Insertion sort of at most four entries (std::sort on a partial std::array trips GCC 12's
    // -Warray-bounds false positive).
    for (int i = 0; i < n; ++i) {
        Index value = pts[i];
        int j = i;
        for (; j > 0 && key[j - 1] > value; --j) key[j] = key[j - 1];
        key[j] = value;
    }
    return key;
}

struct HalfFace {
    FaceKey key;
    Index cell;
    std::int8_t local;
};

std::string fmtPoint(const Vec3& p) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", p.x(), p.y(), p.z()); }

Vec3 cellPointAverage(const RawMesh& raw, Index c) {
    Vec3 sum = Vec3::Zero();
    const Index b = raw.cellPointOffsets[c], e = raw.cellPointOffsets[c + 1];
    for (Index k = b; k < e; ++k) sum += raw.points[raw.cellPoints[k]];
    return sum / static_cast<double>(e - b);
}

// Signed volume of a cell from its own node order (pyramids to the point average). Negative means the
// element is inverted; it is checked before addressing because addressing takes face orientations from
// the owner and would hide an inverted neighbour.
double signedCellVolume(const RawMesh& raw, Index c) {
    const CellType type = raw.cellTypes[c];
    const Index* nodes = raw.cellPoints.data() + raw.cellPointOffsets[c];
    const Vec3 centre = cellPointAverage(raw, c);
    double volume = 0.0;
    for (const LocalFace& lf : localFaces(type)) {
        std::array<Vec3, 4> pts;
        for (int i = 0; i < lf.nPoints; ++i) pts[i] = raw.points[nodes[lf.points[i]]];
        const FaceGeometry g = faceGeometry(std::span<const Vec3>(pts.data(), static_cast<std::size_t>(lf.nPoints)));
        volume += g.area.dot(g.centre - centre) / 3.0;
    }
    return volume;
}

// Spread of the face normals of a cell from its own node order (faceNormalSpread).
double cellFaceNormalSpread(const RawMesh& raw, Index c) {
    const Index* nodes = raw.cellPoints.data() + raw.cellPointOffsets[c];
    std::array<Vec3, 6> areas;
    std::size_t n = 0;
    for (const LocalFace& lf : localFaces(raw.cellTypes[c])) {
        std::array<Vec3, 4> pts;
        for (int i = 0; i < lf.nPoints; ++i) pts[i] = raw.points[nodes[lf.points[i]]];
        if (n < areas.size()) areas[n++] = faceGeometry(std::span<const Vec3>(pts.data(), static_cast<std::size_t>(lf.nPoints))).area;
    }
    return faceNormalSpread(faceNormalTensor(std::span<const Vec3>(areas.data(), n)));
}

// The first five of `cells` by element tag, type and position, each with its `detail`; "; ..." if more.
template <class Detail>
std::string describeCells(const RawMesh& raw, const std::vector<Index>& cells, Detail&& detail) {
    std::string list;
    for (std::size_t i = 0; i < std::min<std::size_t>(cells.size(), 5); ++i) {
        const Index c = cells[i];
        list += fmt::format("{}element {} ({}) at {} {}", i ? "; " : "", raw.cellTags[c], cellTypeName(raw.cellTypes[c]),
                            fmtPoint(cellPointAverage(raw, c)), detail(c));
    }
    return cells.size() > 5 ? list + "; ..." : list;
}

void checkElements(const RawMesh& raw) {
    if (raw.nCells() == 0) throw InputError(fmt::format("{}: 2-D mesh: no volume elements (tetrahedra, hexahedra, prisms or pyramids)", raw.source));
    const Index nPoints = static_cast<Index>(raw.points.size());
    for (Index p = 0; p < nPoints; ++p)
        if (!raw.points[p].allFinite())
            throw InputError(fmt::format("{}: node {} has a non-finite coordinate {}", raw.source,
                                         raw.pointTags.empty() ? p : raw.pointTags[p], fmtPoint(raw.points[p])));
    for (Index c = 0; c < raw.nCells(); ++c)
        for (Index k = raw.cellPointOffsets[c]; k < raw.cellPointOffsets[c + 1]; ++k)
            if (raw.cellPoints[k] < 0 || raw.cellPoints[k] >= nPoints)
                throw InputError(fmt::format("{}: element {} refers to a node that does not exist", raw.source, raw.cellTags[c]));

    // Length scale of the whole mesh, for a relative zero-volume test.
    Vec3 lo = raw.points[0], hi = raw.points[0];
    for (const Vec3& p : raw.points) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
    const double extent = (hi - lo).norm();

    std::vector<double> volumes(raw.nCells());
    tbb::parallel_for(Index(0), raw.nCells(), [&](Index c) { volumes[c] = signedCellVolume(raw, c); });
    std::vector<Index> bad;
    for (Index c = 0; c < raw.nCells(); ++c) {
        // The cube of a mean edge estimate: a cell below 1e-9 of it is degenerate whatever its shape.
        const double scale = std::cbrt(std::abs(volumes[c])) ;
        if (volumes[c] <= 0.0 || scale <= 1e-12 * extent) bad.push_back(c);
    }
    if (!bad.empty())
        throw InputError(fmt::format("{}: {} inverted or zero-volume cell(s): {}", raw.source, bad.size(),
                                     describeCells(raw, bad, [&](Index c) { return fmt::format("volume {:.3e} m3", volumes[c]); })));

    // A positive volume is not enough: a sliver whose face normals (nearly) lie in one plane has no
    // well-defined cell velocity (faceNormalSpread, MeshGeometry.hpp).
    std::vector<double> spreads(raw.nCells());
    tbb::parallel_for(Index(0), raw.nCells(), [&](Index c) { spreads[c] = cellFaceNormalSpread(raw, c); });
    std::vector<Index> flat;
    for (Index c = 0; c < raw.nCells(); ++c)
        if (!(spreads[c] > kMinFaceNormalSpread)) flat.push_back(c);
    if (!flat.empty())
        throw InputError(fmt::format(
            "{}: {} degenerate (flat sliver) cell(s), face normals (nearly) within one plane (spread det(T)/(tr(T)/3)^3 at "
            "most {:.0e}): {}; remesh or optimise these elements",
            raw.source, flat.size(), kMinFaceNormalSpread, describeCells(raw, flat, [&](Index c) {
                return fmt::format("volume {:.3e} m3, face-normal spread {:.2e}", volumes[c], spreads[c]);
            })));
}

} // namespace

Mesh buildMesh(const RawMesh& raw, const BuildOptions& options) {
    checkElements(raw);
    Mesh mesh;
    mesh.source = raw.source;
    mesh.points = raw.points;
    mesh.cellTypes = raw.cellTypes;
    mesh.cellPointOffsets = raw.cellPointOffsets;
    mesh.cellPoints = raw.cellPoints;
    const Index nCells = raw.nCells();

    // 1. Half-faces of every cell, sorted by key: the two sides of an internal face become neighbours.
    std::vector<Index> halfOffsets(nCells + 1, 0);
    for (Index c = 0; c < nCells; ++c) halfOffsets[c + 1] = halfOffsets[c] + static_cast<Index>(localFaces(raw.cellTypes[c]).size());
    std::vector<HalfFace> half(halfOffsets[nCells]);
    tbb::parallel_for(Index(0), nCells, [&](Index c) {
        const Index* nodes = raw.cellPoints.data() + raw.cellPointOffsets[c];
        Index slot = halfOffsets[c];
        const auto faces = localFaces(raw.cellTypes[c]);
        for (std::size_t lf = 0; lf < faces.size(); ++lf) {
            std::array<Index, 4> pts{};
            for (int i = 0; i < faces[lf].nPoints; ++i) pts[i] = nodes[faces[lf].points[i]];
            half[slot++] = {makeKey(pts.data(), faces[lf].nPoints), c, static_cast<std::int8_t>(lf)};
        }
    });
    tbb::parallel_sort(half.begin(), half.end(), [](const HalfFace& a, const HalfFace& b) {
        return a.key != b.key ? a.key < b.key : a.cell < b.cell;
    });

    // 2. Pair them up: internal (two sides), boundary (one side), non-manifold (more) is an error.
    struct InternalFace { Index owner, neighbour; std::size_t half; };
    std::vector<InternalFace> internal;
    std::vector<std::size_t> boundaryHalves;
    internal.reserve(half.size() / 2);
    for (std::size_t i = 0; i < half.size();) {
        std::size_t j = i + 1;
        while (j < half.size() && half[j].key == half[i].key) ++j;
        if (j - i == 1) {
            boundaryHalves.push_back(i);
        } else if (j - i == 2 && half[i].cell != half[i + 1].cell) {
            internal.push_back({half[i].cell, half[i + 1].cell, i});   // sorted by cell: owner is the lower
        } else {
            throw InputError(fmt::format("{}: non-manifold face shared by {} cell sides (elements {} and {}) at {}",
                                         raw.source, j - i, raw.cellTags[half[i].cell], raw.cellTags[half[i + 1].cell],
                                         fmtPoint(raw.points[half[i].key[0]])));
        }
        i = j;
    }
    tbb::parallel_sort(internal.begin(), internal.end(), [](const InternalFace& a, const InternalFace& b) {
        return a.owner != b.owner ? a.owner < b.owner : a.neighbour < b.neighbour;
    });

    // 3. Boundary faces to patches through the physical surface groups.
    struct SurfaceRef { FaceKey key; int group; Index element; };
    std::vector<SurfaceRef> surface;
    for (std::size_t g = 0; g < raw.surfaceGroups.size(); ++g) {
        const SurfaceGroup& group = raw.surfaceGroups[g];
        for (std::size_t e = 0; e + 1 < group.facePointOffsets.size(); ++e) {
            const Index b = group.facePointOffsets[e];
            const int n = group.facePointOffsets[e + 1] - b;
            if (n < 3 || n > 4) throw InputError(fmt::format("{}: surface element {} of group '{}' has {} nodes; expected 3 or 4", raw.source, group.elementTags.at(e), group.name, n));
            surface.push_back({makeKey(group.facePoints.data() + b, n), static_cast<int>(g), static_cast<Index>(e)});
        }
    }
    std::sort(surface.begin(), surface.end(), [](const SurfaceRef& a, const SurfaceRef& b) {
        return a.key != b.key ? a.key < b.key : a.group < b.group;
    });
    for (std::size_t i = 1; i < surface.size(); ++i)
        if (surface[i].key == surface[i - 1].key && surface[i].group != surface[i - 1].group)
            throw InputError(fmt::format("{}: a boundary face at {} is in two physical groups, '{}' and '{}'", raw.source,
                                         fmtPoint(raw.points[surface[i].key[0]]), raw.surfaceGroups[surface[i - 1].group].name,
                                         raw.surfaceGroups[surface[i].group].name));

    auto findSurface = [&](const FaceKey& key) -> const SurfaceRef* {
        auto it = std::lower_bound(surface.begin(), surface.end(), key,
                                   [](const SurfaceRef& s, const FaceKey& k) { return s.key < k; });
        return (it != surface.end() && it->key == key) ? &*it : nullptr;
    };
    std::vector<std::vector<std::size_t>> patchHalves(raw.surfaceGroups.size());
    std::size_t unassigned = 0;
    std::string unassignedList;
    for (std::size_t h : boundaryHalves) {
        const SurfaceRef* s = findSurface(half[h].key);
        if (!s) {
            if (unassigned < 3) {
                Vec3 centre = Vec3::Zero();
                int n = 0;
                for (Index p : half[h].key) if (p >= 0) { centre += raw.points[p]; ++n; }
                unassignedList += fmt::format("{}face of element {} at {}", unassigned ? "; " : "", raw.cellTags[half[h].cell], fmtPoint(centre / n));
            }
            ++unassigned;
            continue;
        }
        patchHalves[s->group].push_back(h);
    }
    if (unassigned > 0)
        throw InputError(fmt::format("{}: {} boundary face(s) belong to no physical surface group (an open mesh, a "
                                     "non-conforming interface, or a missing physical group): {}{}",
                                     raw.source, unassigned, unassignedList, unassigned > 3 ? "; ..." : ""));
    if (!options.ignoreInternalSurfaceElements) {
        std::size_t onBoundary = 0;
        for (const auto& v : patchHalves) onBoundary += v.size();
        if (onBoundary != surface.size()) {
            // Find one surface element that is not a boundary face, for the message.
            std::vector<FaceKey> boundaryKeys;
            for (std::size_t h : boundaryHalves) boundaryKeys.push_back(half[h].key);
            std::sort(boundaryKeys.begin(), boundaryKeys.end());
            for (const SurfaceRef& s : surface)
                if (!std::binary_search(boundaryKeys.begin(), boundaryKeys.end(), s.key)) {
                    const SurfaceGroup& group = raw.surfaceGroups[s.group];
                    throw InputError(fmt::format("{}: surface element {} of physical group '{}' at {} is not on the "
                                                 "boundary of the volume mesh (an internal baffle or a stray element)",
                                                 raw.source, group.elementTags.at(s.element), group.name,
                                                 fmtPoint(raw.points[s.key[0]])));
                }
        }
    }

    // 4. Faces in final order: internal (upper-triangular), then each non-empty patch with faces by owner.
    const Index nInternal = static_cast<Index>(internal.size());
    std::vector<std::size_t> faceHalf(internal.size());
    mesh.owner.resize(internal.size());
    mesh.neighbour.resize(internal.size());
    for (Index f = 0; f < nInternal; ++f) {
        mesh.owner[f] = internal[f].owner;
        mesh.neighbour[f] = internal[f].neighbour;
        faceHalf[f] = internal[f].half;
    }
    mesh.nInternalFaces = nInternal;
    for (std::size_t g = 0; g < raw.surfaceGroups.size(); ++g) {
        auto& halves = patchHalves[g];
        if (halves.empty()) continue;
        std::sort(halves.begin(), halves.end(), [&](std::size_t a, std::size_t b) { return half[a].cell < half[b].cell; });
        Patch patch{raw.surfaceGroups[g].name, raw.surfaceGroups[g].tag, static_cast<Index>(mesh.owner.size()),
                    static_cast<Index>(halves.size())};
        for (std::size_t h : halves) {
            mesh.owner.push_back(half[h].cell);
            faceHalf.push_back(h);
        }
        mesh.patches.push_back(std::move(patch));
    }
    const Index nFaces = static_cast<Index>(mesh.owner.size());

    // Face points in the owner's outward order.
    mesh.facePointOffsets.assign(nFaces + 1, 0);
    for (Index f = 0; f < nFaces; ++f)
        mesh.facePointOffsets[f + 1] = mesh.facePointOffsets[f] + (half[faceHalf[f]].key[3] < 0 ? 3 : 4);
    mesh.facePoints.resize(mesh.facePointOffsets[nFaces]);
    std::vector<Index> faceOfHalf(half.size(), -1);
    for (Index f = 0; f < nFaces; ++f) {
        const std::size_t h = faceHalf[f];
        faceOfHalf[h] = f;
        if (f < nInternal) faceOfHalf[h + 1] = f;
        const HalfFace& hf = half[h];   // the owner's side (lower cell) is first in sort order
        const LocalFace& lf = localFaces(raw.cellTypes[hf.cell])[hf.local];
        const Index* nodes = raw.cellPoints.data() + raw.cellPointOffsets[hf.cell];
        for (int i = 0; i < lf.nPoints; ++i) mesh.facePoints[mesh.facePointOffsets[f] + i] = nodes[lf.points[i]];
    }

    // cell -> faces in local-face order.
    mesh.cellFaceOffsets = halfOffsets;
    mesh.cellFaces.assign(half.size(), -1);
    for (std::size_t h = 0; h < half.size(); ++h)
        mesh.cellFaces[halfOffsets[half[h].cell] + half[h].local] = faceOfHalf[h];

    // 5. One connected region: a solver on two disjoint regions is almost always a meshing mistake.
    {
        std::vector<Index> region(nCells, -1);
        std::vector<Index> stack;
        std::vector<Index> regionSeeds;
        for (Index seed = 0; seed < nCells; ++seed) {
            if (region[seed] >= 0) continue;
            const Index id = static_cast<Index>(regionSeeds.size());
            regionSeeds.push_back(seed);
            region[seed] = id;
            stack.push_back(seed);
            while (!stack.empty()) {
                const Index c = stack.back();
                stack.pop_back();
                for (Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) {
                    const Index f = mesh.cellFaces[k];
                    if (f >= nInternal) continue;
                    const Index other = mesh.owner[f] == c ? mesh.neighbour[f] : mesh.owner[f];
                    if (region[other] < 0) { region[other] = id; stack.push_back(other); }
                }
            }
        }
        if (regionSeeds.size() > 1) {
            std::string where;
            for (std::size_t r = 0; r < std::min<std::size_t>(regionSeeds.size(), 4); ++r)
                where += fmt::format("{}region {} contains element {} at {}", r ? "; " : "", r, raw.cellTags[regionSeeds[r]],
                                     fmtPoint(cellPointAverage(raw, regionSeeds[r])));
            throw InputError(fmt::format("{}: the mesh has {} disconnected regions: {}", raw.source, regionSeeds.size(), where));
        }
    }

    computeGeometry(mesh);

    // 6. Every cell closed: the outward area vectors sum to zero (a consequence of consistent faces; a
    // failure means a face list bug or a corrupt element).
    for (Index c = 0; c < nCells; ++c)
        if (const double closure = cellClosureError(mesh, c); closure > 1e-10)
            throw InputError(fmt::format("{}: open cell: element {} at {} has face area vectors summing to {:.3e} of their total",
                                         raw.source, raw.cellTags[c], fmtPoint(mesh.cellCentres[c]), closure));
    return mesh;
}

} // namespace cgdem::mesh
