#include "mesh/BoxMesh.hpp"

#include <map>
#include <random>

#include "mesh/CellShapes.hpp"

namespace cgdem::mesh {

RawMesh makeBoxMesh(const BoxSpec& spec) {
    RawMesh raw;
    raw.source = "box mesh";
    const int nx = spec.cells[0], ny = spec.cells[1], nz = spec.cells[2];   // not a structured binding: clang 14 cannot capture those
    const Vec3 spacing = (spec.upper - spec.lower).cwiseQuotient(Vec3(nx, ny, nz));
    auto pointIndex = [&](int i, int j, int k) { return static_cast<Index>((k * (ny + 1) + j) * (nx + 1) + i); };
    std::mt19937 rng(spec.seed);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    for (int k = 0; k <= nz; ++k)
        for (int j = 0; j <= ny; ++j)
            for (int i = 0; i <= nx; ++i) {
                Vec3 p = spec.lower + Vec3(i, j, k).cwiseProduct(spacing);
                const bool interior = i > 0 && i < nx && j > 0 && j < ny && k > 0 && k < nz;
                if (interior && spec.jitter > 0.0) {
                    const Vec3 shift(uniform(rng), uniform(rng), uniform(rng));
                    p += spec.jitter * shift.cwiseProduct(spacing);
                }
                raw.points.push_back(p);
                raw.pointTags.push_back(static_cast<std::int64_t>(raw.points.size()));
            }

    std::int64_t tag = 1;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const Index v[8] = {pointIndex(i, j, k),         pointIndex(i + 1, j, k),     pointIndex(i + 1, j + 1, k),
                                    pointIndex(i, j + 1, k),     pointIndex(i, j, k + 1),     pointIndex(i + 1, j, k + 1),
                                    pointIndex(i + 1, j + 1, k + 1), pointIndex(i, j + 1, k + 1)};
                if (spec.type == CellType::Hexa) {
                    raw.addCell(CellType::Hexa, v, tag++);
                } else if (spec.type == CellType::Prism) {
                    const Index a[6] = {v[0], v[1], v[2], v[4], v[5], v[6]};
                    const Index b[6] = {v[0], v[2], v[3], v[4], v[6], v[7]};
                    raw.addCell(CellType::Prism, a, tag++);
                    raw.addCell(CellType::Prism, b, tag++);
                } else {
                    // Kuhn subdivision: the 6 monotone paths from corner 000 to 111; conforming between
                    // neighbouring box cells because every box cell is cut the same way.
                    static constexpr int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
                    auto corner = [&](int bits) {   // bit 0 = x, 1 = y, 2 = z
                        static constexpr int map[8] = {0, 1, 3, 2, 4, 5, 7, 6};   // xyz bits -> gmsh hex node
                        return v[map[bits]];
                    };
                    for (const auto& perm : perms) {
                        int bits = 0;
                        Index tet[4];
                        tet[0] = corner(bits);
                        for (int s = 0; s < 3; ++s) { bits |= 1 << perm[s]; tet[s + 1] = corner(bits); }
                        const Vec3 e1 = raw.points[tet[1]] - raw.points[tet[0]];
                        const Vec3 e2 = raw.points[tet[2]] - raw.points[tet[0]];
                        const Vec3 e3 = raw.points[tet[3]] - raw.points[tet[0]];
                        if (e1.cross(e2).dot(e3) < 0.0) std::swap(tet[1], tet[2]);
                        raw.addCell(CellType::Tetra, tet, tag++);
                    }
                }
            }

    // Boundary surface elements: the cell faces whose points all lie on one side of the box.
    std::map<std::string, int> groupOf;
    for (const std::string& name : spec.sideNames)
        if (!groupOf.count(name)) {
            groupOf[name] = static_cast<int>(raw.surfaceGroups.size());
            SurfaceGroup group;
            group.name = name;
            group.tag = static_cast<int>(raw.surfaceGroups.size()) + 1;
            raw.surfaceGroups.push_back(std::move(group));
        }
    auto gridCoord = [&](Index p, int axis) {
        const int n[3] = {nx + 1, ny + 1, nz + 1};
        const int i = p % n[0], j = (p / n[0]) % n[1], k = p / (n[0] * n[1]);
        return axis == 0 ? i : axis == 1 ? j : k;
    };
    for (Index c = 0; c < raw.nCells(); ++c) {
        const Index* nodes = raw.cellPoints.data() + raw.cellPointOffsets[c];
        for (const LocalFace& lf : localFaces(raw.cellTypes[c])) {
            for (int side = 0; side < 6; ++side) {
                const int axis = side / 2;
                const int value = side % 2 == 0 ? 0 : spec.cells[axis];
                bool onSide = true;
                for (int q = 0; q < lf.nPoints && onSide; ++q) onSide = gridCoord(nodes[lf.points[q]], axis) == value;
                if (!onSide) continue;
                SurfaceGroup& group = raw.surfaceGroups[groupOf[spec.sideNames[side]]];
                for (int q = 0; q < lf.nPoints; ++q) group.facePoints.push_back(nodes[lf.points[q]]);
                group.facePointOffsets.push_back(static_cast<Index>(group.facePoints.size()));
                group.elementTags.push_back(tag++);
                break;
            }
        }
    }
    return raw;
}

} // namespace cgdem::mesh
