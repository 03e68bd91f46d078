// Sliver tetrahedra and stretched prisms: coupled runs (gas + a few hundred parcels,
// as test_coupled_hard_cases.cpp) on meshes with very bad cells must run stably or be refused with a clear
// message naming the mesh entity. The mesh checks (mesh/MeshBuilder.cpp) refuse inverted and zero-volume
// cells only; any cell of positive volume is accepted, however flat, so such a mesh must run, or be refused
// later with a message that lets the user find the cell.
//   (a) tetrahedra with slivers (four points near a circle, no short edge, almost no volume: Cheng, Dey,
//       Edelsbrunner, Facello & Teng 2000, "Sliver exudation", J. ACM 47): 6 Kuhn tetrahedra per box cell,
//       interior points jittered, and wherever two tetrahedra that share a face have opposite vertices p, q
//       whose segment crosses that face next to one of its edges (a, b), the 2-3 flip (Joe 1991, Computer
//       Aided Geometric Design 8) replaces them by three, one of which is the sliver (a, b, p, q) spanning a
//       box-cell face, of a height of order the jitter. Jitter 1 % of h gives slivers of dihedral angles of a
//       few degrees and less (the run keeps those of 0.5° and more), jitter 1e-7 of h ones of volume 1e-7 of a
//       regular cell and less. Without jitter the four points are exactly coplanar (dyadic coordinates): a
//       zero-volume cell, which the mesh checks must refuse, naming it.
//   (b) stretched prisms from a triangulated floor extruded by gmsh (Extrude with Layers): 40 pancake layers
//       of 0.05 mm under 5 mm triangles at the distributor (edge aspect ratio about 100), where the bed sits,
//       and needles, 1 mm triangles in 2 layers of 50 mm (edge aspect ratio 50 and more).
// Each mesh is also run with zero parcels (the gas alone, in the coupled scene), so that a failure tells the
// gas solver's from the coupling's. The gas-only stretched tet duct is test_gas_turbulence_bounded.cpp.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "StabilityRun.hpp"
#include "engine/gas/GasSettings.hpp"
#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"
#include "mesh/MeshQuality.hpp"

using namespace cgdem;
using mesh::Index;
using mesh::Vec3;

namespace {

constexpr double kG = 9.81;
constexpr double kMinVoidage = 0.35;   // [coupling] min_voidage default

double speedBound(double height, double inletVelocity) {   // as test_coupled_hard_cases.cpp
    return std::sqrt(2.0 * kG * height) + 3.0 * inletVelocity / kMinVoidage;
}

double signedVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) { return (b - a).cross(c - a).dot(d - a) / 6.0; }

// Shape measures of a tetrahedron: the smallest dihedral angle [deg], and the volume over that of the regular
// tetrahedron of the same root-mean-square edge, 6 sqrt(2) V / l_rms^3 (1 regular, 0 flat).
struct TetShape {
    double minDihedral = 180.0;
    double volumeRatio = 1.0;
};
TetShape tetShape(const std::array<Vec3, 4>& p) {
    TetShape s;
    double squares = 0.0;
    for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) {
            squares += (p[j] - p[i]).squaredNorm();
            int k = 0;
            while (k == i || k == j) ++k;
            const int l = 6 - i - j - k;
            const Vec3 e = (p[j] - p[i]).normalized();
            Vec3 u = p[k] - p[i], v = p[l] - p[i];
            u -= u.dot(e) * e;
            v -= v.dot(e) * e;
            const double angle = std::acos(std::clamp(u.dot(v) / (u.norm() * v.norm()), -1.0, 1.0)) * 180.0 / M_PI;
            s.minDihedral = std::min(s.minDihedral, angle);
        }
    const double rms = std::sqrt(squares / 6.0);
    s.volumeRatio = 6.0 * std::sqrt(2.0) * std::abs(signedVolume(p[0], p[1], p[2], p[3])) / (rms * rms * rms);
    return s;
}

// Worst cell shapes of an addressed mesh: edge aspect ratio (longest over shortest edge of a cell), and for
// tetrahedra the measures above; plus the OpenFOAM checkMesh figures of mesh/MeshQuality.hpp.
struct MeshShapes {
    double maxEdgeAspect = 0.0;
    double minDihedral = 180.0, minVolumeRatio = 1.0;
    long slivers = 0;   // tetrahedra with a dihedral angle below 5°
    double minVolume = 0.0, maxVolume = 0.0;
    mesh::MeshQuality quality;
};
MeshShapes measure(const mesh::Mesh& m) {
    MeshShapes s;
    for (Index c = 0; c < m.nCells(); ++c) {
        double shortest = 1e300, longest = 0.0;
        for (Index k = m.cellFaceOffsets[c]; k < m.cellFaceOffsets[c + 1]; ++k) {
            const Index f = m.cellFaces[k], b = m.facePointOffsets[f], n = m.facePointOffsets[f + 1] - b;
            for (Index q = 0; q < n; ++q) {
                const double l = (m.points[m.facePoints[b + (q + 1) % n]] - m.points[m.facePoints[b + q]]).norm();
                shortest = std::min(shortest, l);
                longest = std::max(longest, l);
            }
        }
        s.maxEdgeAspect = std::max(s.maxEdgeAspect, longest / shortest);
        if (m.cellTypes[c] == mesh::CellType::Tetra) {
            const Index o = m.cellPointOffsets[c];
            const TetShape t = tetShape({m.points[m.cellPoints[o]], m.points[m.cellPoints[o + 1]], m.points[m.cellPoints[o + 2]],
                                         m.points[m.cellPoints[o + 3]]});
            s.minDihedral = std::min(s.minDihedral, t.minDihedral);
            s.minVolumeRatio = std::min(s.minVolumeRatio, t.volumeRatio);
            s.slivers += t.minDihedral < 5.0;
        }
    }
    s.quality = mesh::computeQuality(m);
    s.minVolume = *std::min_element(m.cellVolumes.begin(), m.cellVolumes.end());
    s.maxVolume = *std::max_element(m.cellVolumes.begin(), m.cellVolumes.end());
    return s;
}

void printShapes(const std::string& name, const MeshShapes& s, long cells) {
    std::printf("[%s] %ld cells: max edge aspect %.1f, min dihedral %.3g deg, min volume ratio %.3g, %ld tets below 5 deg, "
                "cell volume %.3g..%.3g m3; checkMesh: max aspect %.3g, max non-orthogonality %.1f deg, max skewness %.3g\n",
                name.c_str(), cells, s.maxEdgeAspect, s.minDihedral, s.minVolumeRatio, s.slivers, s.minVolume, s.maxVolume,
                s.quality.maxAspectRatio, s.quality.maxNonOrthogonality, s.quality.maxSkewness);
}

// ---- (a) sliver tetrahedra

// The box of the sliver runs: dyadic coordinates (every unjittered point a multiple of 2^-7 m), so that the
// coplanar case is exactly flat.
constexpr double kSliverWidth = 0.0625, kSliverHeight = 0.125;

struct SliverMesh {
    mesh::RawMesh raw;
    long slivers = 0;                        // flips made
    std::vector<std::int64_t> sliverTags;    // cell tag of each flip's sliver (tetrahedra numbered from 1)
};

// Kuhn tetrahedra of 8 x 8 x 16 box cells, interior points jittered by `jitter` h, then up to `maxFlips` 2-3
// flips that each make a sliver (see the top). A flip is made when p q crosses the shared face (a, b, c) — the
// three new tetrahedra (a, b, p, q), (b, c, p, q), (c, a, p, q) are all positive — or, without jitter, meets
// its edge exactly (one of them is flat, the others positive) and the smallest new one is flatter than a
// tenth of a regular tetrahedron and its smallest dihedral angle is at least `minDihedral` [deg].
SliverMesh sliverMesh(double jitter, long maxFlips, double minDihedral = 0.0) {
    mesh::BoxSpec spec;
    spec.upper = Vec3(kSliverWidth, kSliverWidth, kSliverHeight);
    spec.cells = {8, 8, 16};
    spec.type = mesh::CellType::Tetra;
    spec.jitter = jitter;
    spec.seed = 7;
    spec.sideNames = {"walls", "walls", "walls", "walls", "inlet", "outlet"};
    SliverMesh out;
    out.raw = mesh::makeBoxMesh(spec);
    mesh::RawMesh& raw = out.raw;
    std::vector<std::array<Index, 4>> tets(raw.nCells());
    for (Index c = 0; c < raw.nCells(); ++c)
        for (int k = 0; k < 4; ++k) tets[c][k] = raw.cellPoints[raw.cellPointOffsets[c] + k];
    // Internal faces: sorted point triple -> the (up to two) tetrahedra holding it.
    std::map<std::array<Index, 3>, std::vector<Index>> faces;
    for (Index c = 0; c < raw.nCells(); ++c)
        for (int skip = 0; skip < 4; ++skip) {
            std::array<Index, 3> f;
            for (int k = 0, n = 0; k < 4; ++k) if (k != skip) f[n++] = tets[c][k];
            std::sort(f.begin(), f.end());
            faces[f].push_back(c);
        }
    const auto& x = raw.points;
    std::vector<char> used(raw.nCells(), 0);
    std::vector<std::array<Index, 4>> added;
    std::vector<Index> firstSliver;   // index in `added` of each flip's sliver
    for (const auto& entry : faces) {
        const auto& f = entry.first;        // not a structured binding: clang 14 cannot capture those
        const auto& cells = entry.second;
        if (out.slivers >= maxFlips) break;
        if (cells.size() != 2 || used[cells[0]] || used[cells[1]]) continue;
        auto opposite = [&](Index c) {
            for (Index p : tets[c]) if (p != f[0] && p != f[1] && p != f[2]) return p;
            return Index(-1);
        };
        const Index p = opposite(cells[0]), q = opposite(cells[1]);
        std::array<std::array<Index, 4>, 3> next{{{f[0], f[1], p, q}, {f[1], f[2], p, q}, {f[2], f[0], p, q}}};
        std::array<double, 3> v;
        for (int k = 0; k < 3; ++k) v[k] = signedVolume(x[next[k][0]], x[next[k][1]], x[next[k][2]], x[next[k][3]]);
        // Orientation of the triple: make the largest positive.
        const double largest = *std::max_element(v.begin(), v.end()), smallest = *std::min_element(v.begin(), v.end());
        const double sign = std::abs(largest) >= std::abs(smallest) ? 1.0 : -1.0;
        int flat = 0, positive = 0;
        for (double& w : v) { w *= sign; flat += w == 0.0; positive += w > 0.0; }
        if (!(positive == 3 || (jitter == 0.0 && positive == 2 && flat == 1))) continue;
        int thinnest = 0;
        double ratio = 1.0, dihedral = 180.0;
        for (int k = 0; k < 3; ++k) {
            auto& t = next[k];
            if (sign < 0.0) std::swap(t[0], t[1]);
            const TetShape shape = tetShape({x[t[0]], x[t[1]], x[t[2]], x[t[3]]});
            if (shape.volumeRatio < ratio) { ratio = shape.volumeRatio; thinnest = k; }
            dihedral = std::min(dihedral, shape.minDihedral);
        }
        if (ratio > 0.1 || dihedral < minDihedral) continue;
        used[cells[0]] = used[cells[1]] = 1;
        for (int k = 0; k < 3; ++k) {
            if (k == thinnest) firstSliver.push_back(static_cast<Index>(added.size()));
            added.push_back(next[k]);
        }
        ++out.slivers;
    }
    // The new element soup: the untouched tetrahedra, then the flipped ones.
    mesh::RawMesh result;
    result.source = "sliver mesh";
    result.points = raw.points;
    result.pointTags = raw.pointTags;
    result.surfaceGroups = raw.surfaceGroups;
    std::int64_t tag = 1;
    for (Index c = 0; c < raw.nCells(); ++c)
        if (!used[c]) result.addCell(mesh::CellType::Tetra, tets[c].data(), tag++);
    const Index firstAdded = result.nCells();
    for (const auto& t : added) result.addCell(mesh::CellType::Tetra, t.data(), tag++);
    out.raw = std::move(result);
    for (Index k : firstSliver) out.sliverTags.push_back(firstAdded + k + 1);   // cell tag = position + 1
    return out;
}

// The element soup as a gmsh 2.2 ASCII .msh: surface groups as physical surfaces 1..n, the cells as the
// physical volume "bed"; surface elements numbered first, then the cells (element tag = surface count + cell tag).
std::string mshOf(const mesh::RawMesh& raw, std::int64_t& surfaceElements) {
    std::ostringstream s;
    s << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n" << raw.surfaceGroups.size() + 1 << "\n";
    for (std::size_t g = 0; g < raw.surfaceGroups.size(); ++g) s << "2 " << g + 1 << " \"" << raw.surfaceGroups[g].name << "\"\n";
    const std::size_t volumeTag = raw.surfaceGroups.size() + 1;
    s << "3 " << volumeTag << " \"bed\"\n$EndPhysicalNames\n$Nodes\n" << raw.points.size() << "\n";
    s.precision(17);   // the coordinates bit for bit
    for (std::size_t p = 0; p < raw.points.size(); ++p)
        s << p + 1 << " " << raw.points[p].x() << " " << raw.points[p].y() << " " << raw.points[p].z() << "\n";
    surfaceElements = 0;
    for (const auto& g : raw.surfaceGroups) surfaceElements += static_cast<std::int64_t>(g.facePointOffsets.size()) - 1;
    s << "$EndNodes\n$Elements\n" << surfaceElements + raw.nCells() << "\n";
    std::int64_t id = 1;
    for (std::size_t g = 0; g < raw.surfaceGroups.size(); ++g) {
        const auto& group = raw.surfaceGroups[g];
        for (std::size_t f = 0; f + 1 < group.facePointOffsets.size(); ++f) {
            const Index b = group.facePointOffsets[f], n = group.facePointOffsets[f + 1] - b;
            s << id++ << (n == 3 ? " 2" : " 3") << " 2 " << g + 1 << " " << g + 1;
            for (Index k = 0; k < n; ++k) s << " " << group.facePoints[b + k] + 1;
            s << "\n";
        }
    }
    for (Index c = 0; c < raw.nCells(); ++c) {
        s << id++ << " 4 2 " << volumeTag << " 1";
        for (Index k = raw.cellPointOffsets[c]; k < raw.cellPointOffsets[c + 1]; ++k) s << " " << raw.cellPoints[k] + 1;
        s << "\n";
    }
    s << "$EndElements\n";
    return s.str();
}

// Glass parcels of 3 mm filling the lower half of the column, fluidized at 2 m/s (about 1.4 U_mf, Wen & Yu
// 1966), for 50 gas steps of 1 ms; `file` is the case's mesh.
std::string coupledCase(const std::string& file, double width, double height, double inlet, int count, double end) {
    return "[mesh]\nfile = \"" + file + "\"\n"
           "[boundary.inlet]\ntype = \"velocity_inlet\"\nnormal_velocity = " + std::to_string(inlet) + "\n"
           "[boundary.outlet]\ntype = \"pressure_outlet\"\n[boundary.walls]\ntype = \"wall\"\n"
           "[particles]\ndensity = 2523\ndiameter = 3e-3\ncount = " + std::to_string(count) + "\ncount_of = \"parcels\"\n"
           "fill = \"box [0, 0, 0] [" + std::to_string(width) + ", " + std::to_string(width) + ", " + std::to_string(0.5 * height) +
           "]\"\nrestitution = 0.9\n[gas]\ndensity = 1.2\nviscosity = 1.8e-5\ndt = 1e-3\n"
           "[coupling]\ndrag = \"gidaspow\"\n[time]\nend = " + std::to_string(end) + "\n";
}

// Runs the coupled case on the mesh, written as slivers.msh; `elementTags` are the .msh element tags of the
// slivers (surface elements come first in the file).
stability::Watch runSlivers(const std::string& name, const SliverMesh& m, std::vector<std::int64_t>& elementTags,
                            int parcels = 400) {
    const auto dir = stability::writeCase(name, coupledCase("slivers.msh", kSliverWidth, kSliverHeight, 2.0, parcels, 0.05));
    std::int64_t surfaceElements = 0;
    std::ofstream(dir / "slivers.msh") << mshOf(m.raw, surfaceElements);
    elementTags.clear();
    for (std::int64_t tag : m.sliverTags) elementTags.push_back(surfaceElements + tag);
    return stability::run(dir);
}

// The element numbers a message names ("element 123").
std::vector<std::int64_t> elementsNamed(const std::string& message) {
    std::vector<std::int64_t> tags;
    for (std::size_t at = message.find("element "); at != std::string::npos; at = message.find("element ", at + 8)) {
        const std::size_t digits = at + 8;
        if (digits < message.size() && std::isdigit(static_cast<unsigned char>(message[digits])))
            tags.push_back(std::stoll(message.substr(digits)));
    }
    return tags;
}

// A refusal as a bad mesh must get one: the message names the mesh file and the offending
// element by its number in that file (one of the slivers).
void expectRefusalNamingASliver(const stability::Watch& w, const std::vector<std::int64_t>& sliverElements) {
    ASSERT_NE(w.refusal, "");
    EXPECT_NE(w.refusal.find("slivers.msh"), std::string::npos) << "names the mesh file: " << w.refusal;
    const auto named = elementsNamed(w.refusal);
    const bool namesSliver = std::any_of(named.begin(), named.end(), [&](std::int64_t t) {
        return std::find(sliverElements.begin(), sliverElements.end(), t) != sliverElements.end();
    });
    EXPECT_TRUE(namesSliver) << "names a sliver by its element number in slivers.msh: " << w.refusal;
    EXPECT_EQ(w.steps, 0);
}

} // namespace

// Jitter 1 % of h, slivers with dihedral angles from 0.5° to a few degrees and a face-normal spread (cell
// determinant, mesh/MeshGeometry.hpp) of 1e-8 to 1e-7. Before the mesh checks refused them, the gas alone
// diverged on this mesh within five steps (917 m/s from a 2 m/s inlet) at every time step, corrector count,
// convection scheme and velocity update tried: the face-flux reconstruction amplifies flux errors by
// 1/spread. They are refused, naming the file and the element.
TEST(BadCellShapes, SliverTetrahedraAreRefusedNamingTheElement) {
    const SliverMesh m = sliverMesh(0.01, 100000, 0.5);
    EXPECT_GT(m.slivers, 100);
    std::vector<std::int64_t> elements;
    const auto w = runSlivers("slivers", m, elements);
    expectRefusalNamingASliver(w, elements);
    EXPECT_NE(w.refusal.find("degenerate (flat sliver) cell(s)"), std::string::npos) << w.refusal;
}

// Jitter 1e-7 of h: slivers of volume ratio 1e-7 and below, dihedral angles of 1e-5°, of positive volume
// but with face normals within one plane to 1e-12 (no cell velocity can be reconstructed from their face
// fluxes). The mesh checks refuse them before anything runs, naming the file, the element and where it is.
TEST(BadCellShapes, ExtremeSliverTetrahedraAreRefusedNamingTheElement) {
    const SliverMesh m = sliverMesh(1e-7, 100000, 0.0);
    // The case is the one it claims, measured on the element soup (the mesh builder refuses it).
    double minDihedral = 180.0, minVolumeRatio = 1.0;
    for (Index c = 0; c < m.raw.nCells(); ++c) {
        std::array<Vec3, 4> p;
        for (int k = 0; k < 4; ++k) p[k] = m.raw.points[m.raw.cellPoints[m.raw.cellPointOffsets[c] + k]];
        const TetShape shape = tetShape(p);
        minDihedral = std::min(minDihedral, shape.minDihedral);
        minVolumeRatio = std::min(minVolumeRatio, shape.volumeRatio);
    }
    std::printf("[extreme_slivers mesh] %ld 2-3 flips, min dihedral %.3g deg, min volume ratio %.3g\n", m.slivers,
                minDihedral, minVolumeRatio);
    EXPECT_GT(m.slivers, 100);
    EXPECT_LT(minDihedral, 1e-4);
    EXPECT_LT(minVolumeRatio, 1e-6);
    EXPECT_GT(minVolumeRatio, 0.0) << "positive volumes: the zero-volume check alone would not catch them";
    std::vector<std::int64_t> elements;
    const auto w = runSlivers("extreme_slivers", m, elements);
    expectRefusalNamingASliver(w, elements);
    EXPECT_NE(w.refusal.find("degenerate (flat sliver) cell(s)"), std::string::npos) << w.refusal;
}

// No jitter: one flip across a box-cell face makes a tetrahedron of four exactly coplanar points. The mesh
// checks refuse it before anything runs, naming the file, the element and where it is.
TEST(BadCellShapes, FlatSliverIsRefusedNamingTheElement) {
    const SliverMesh m = sliverMesh(0.0, 1);
    ASSERT_EQ(m.slivers, 1);
    std::vector<std::int64_t> elements;
    const auto w = runSlivers("flat_sliver", m, elements);
    expectRefusalNamingASliver(w, elements);
    EXPECT_NE(w.refusal.find("1 inverted or zero-volume cell(s)"), std::string::npos) << w.refusal;
}

namespace {

// ---- (b) stretched prisms

constexpr double kPrismWidth = 0.03, kPrismHeight = 0.1;

// A triangulated square floor (triangles of `triangle` m) extruded over the column height in `layers` (gmsh
// Layers syntax, e.g. "{40, 19}, {0.02, 1}"): prisms only.
std::string prismGeo(double triangle, const std::string& layers) {
    return "SetFactory(\"Built-in\");\nw = " + std::to_string(kPrismWidth) + ";\nh = " + std::to_string(kPrismHeight) +
           ";\ns = " + std::to_string(triangle) + ";\n"
           "Mesh.MeshSizeMin = s;\nMesh.MeshSizeMax = s;\n"
           "Point(1) = {0, 0, 0, s};\nPoint(2) = {w, 0, 0, s};\nPoint(3) = {w, w, 0, s};\nPoint(4) = {0, w, 0, s};\n"
           "Line(1) = {1, 2};\nLine(2) = {2, 3};\nLine(3) = {3, 4};\nLine(4) = {4, 1};\n"
           "Curve Loop(1) = {1, 2, 3, 4};\nPlane Surface(1) = {1};\n"
           "out[] = Extrude{0, 0, h}{ Surface{1}; Layers{" + layers + "}; Recombine; };\n"
           "Physical Surface(\"inlet\") = {1};\nPhysical Surface(\"outlet\") = {out[0]};\n"
           "Physical Surface(\"walls\") = {out[2], out[3], out[4], out[5]};\nPhysical Volume(\"bed\") = {out[1]};\n";
}

// The gas's largest speed and largest momentum dominance (GasStepReport::momentumDominance) over a run.
struct GasWatch {
    double maxSpeed = 0.0;
    double maxDominance = 0.0;
};

stability::Watch runPrisms(const std::string& name, double triangle, const std::string& layers, double inlet, int parcels,
                           const std::vector<std::string>& overrides = {}, GasWatch* gas = nullptr) {
    const auto dir = stability::writeCase(name, coupledCase("prisms.geo", kPrismWidth, kPrismHeight, inlet, parcels, 0.05));
    std::ofstream(dir / "prisms.geo") << prismGeo(triangle, layers);
    GasWatch seen;
    auto w = stability::run(dir, overrides, [&](const graph::SimulationState& state) {
        seen.maxSpeed = std::max(seen.maxSpeed, stability::summaryValue(state, "gas.max_velocity_m_s"));
        seen.maxDominance = stability::summaryValue(state, "gas.max_momentum_dominance");
    });
    std::printf("[%s gas] max speed %.3g m/s, momentum dominance up to %.3g\n", name.c_str(), seen.maxSpeed, seen.maxDominance);
    if (gas) *gas = seen;
    return w;
}

// The case is the one it claims: prisms only, as stretched as stated.
void expectPrismMesh(const std::string& name, double triangle, const std::string& layers, double minEdgeAspect) {
    const auto dir = stability::writeCase(name + "_mesh", coupledCase("prisms.geo", kPrismWidth, kPrismHeight, 1.0, 0, 0.05));
    std::ofstream(dir / "prisms.geo") << prismGeo(triangle, layers);
    const auto m = io::loadCaseMesh(io::loadConfig(dir / "case.toml", {}));
    for (auto t : m->cellTypes) ASSERT_EQ(t, mesh::CellType::Prism);
    const MeshShapes shapes = measure(*m);
    printShapes(name + " mesh", shapes, m->nCells());
    EXPECT_GT(shapes.maxEdgeAspect, minEdgeAspect);
}

} // namespace

// Pancakes: 40 layers of 0.05 mm over the first 2 mm under 5 mm triangles (edge aspect about 100), then 19
// layers of 5 mm. The bottom parcels (3 mm) sit across all 40 thin layers, each parcel up to 40 times the
// volume of a thin cell (22–39 measured in the cell holding a centre).
// The quality figures are mild (non-orthogonality 10°, skewness 0.16, cell determinant 0.006), but the gas
// crosses a thin layer 40 times per step (2 m/s, dt 1 ms): PISO diverges within 11 steps (at dt 1e-3 and
// 1e-4 alike, at 2 to 6 correctors), and the run stops naming that cause and the remedies. Outer iterations
// with relaxation (PIMPLE), or no momentum predictor, keep the gas bounded. With the parcels and no
// smoothing the voidage jumps between cells a fortieth of a parcel and the gas diverges even so (at any dt,
// corrector count, scheme or voidage model tried): the run stops naming the parcel-to-cell volume ratio and
// what to smooth. Smoothed over 6 mm (two parcel diameters) it runs.
TEST(BadCellShapes, ThinPrismLayersUnderTheBedRunWithTheirRemediesAndAreExplainedWithout) {
    const double triangle = 0.005, inlet = 2.0;
    const std::string layers = "{40, 19}, {0.02, 1}";
    expectPrismMesh("thin_prisms", triangle, layers, 50.0);
    const std::vector<std::string> pimple = {"gas.outer_correctors=3", "gas.velocity_relaxation=0.7"};
    // The gas alone, PISO as configured by default: refused, saying why.
    const auto piso = runPrisms("thin_prisms_piso", triangle, layers, inlet, 0);
    EXPECT_NE(piso.refusal.find("likely cause: the gas crosses cells much thinner than it moves in a step"), std::string::npos)
        << piso.refusal;
    EXPECT_NE(piso.refusal.find("gas.outer_correctors"), std::string::npos) << piso.refusal;
    // With either remedy the message names: stable, the gas near its inlet speed.
    for (const auto& [label, overrides] :
         std::vector<std::pair<std::string, std::vector<std::string>>>{{"pimple", pimple}, {"no_predictor", {"gas.momentum_predictor=\"off\""}}}) {
        GasWatch gas;
        const auto w = runPrisms("thin_prisms_" + label, triangle, layers, inlet, 0, overrides, &gas);
        stability::expectStable(w, kMinVoidage, speedBound(kPrismHeight, inlet));
        EXPECT_GT(gas.maxDominance, gas::kHighMomentumDominance) << label << ": the case is as hard as it claims";
        EXPECT_LT(gas.maxSpeed, 3.0 * inlet) << label << ": a developing laminar flow peaks near twice the mean speed";
    }
    // 300 parcels, unsmoothed, without the predictor: refused, naming the parcels as the cause and the remedy.
    const std::vector<std::string> noPredictor = {"gas.momentum_predictor=\"off\""};
    const auto unsmoothed = runPrisms("thin_prisms_unsmoothed", triangle, layers, inlet, 300, noPredictor);
    EXPECT_NE(unsmoothed.refusal.find("likely cause: parcels up to"), std::string::npos) << unsmoothed.refusal;
    EXPECT_NE(unsmoothed.refusal.find("coupling.smoothing"), std::string::npos) << unsmoothed.refusal;
    EXPECT_EQ(unsmoothed.lost, 0);
    // Smoothed by diffusion over two parcel diameters: stable, none lost, the gas bounded. Its peak speed is
    // noisy in the thin cells under the bed, where the parcels' voidage changes fastest: 9.5 m/s measured
    // without the predictor, 22 m/s with PIMPLE, against 2.8 m/s interstitial in the bed.
    std::vector<std::string> smoothing = noPredictor;
    smoothing.insert(smoothing.end(), {"coupling.smoothing=\"diffusion\"", "coupling.bandwidth=0.006"});
    GasWatch gas;
    const auto smoothed = runPrisms("thin_prisms_smoothed", triangle, layers, inlet, 300, smoothing, &gas);
    stability::expectStable(smoothed, kMinVoidage, speedBound(kPrismHeight, inlet));
    EXPECT_EQ(smoothed.parcels, 300) << "nothing leaves in 50 ms";
    EXPECT_LT(gas.maxSpeed, 6.0 * inlet);
}

// Needles: 1 mm triangles in 2 layers of 50 mm (edge aspect 50 and more): the parcels are three cells wide.
// The gas alone runs. With the parcels and no smoothing, each 3 mm parcel's volume lands in one needle cell,
// which it overfills (14 mm³ in 12–27 mm³), so the cell clamps at ε_min = 0.35 beside cells at ε = 1: the
// packed-bed drag of a bed that is one parcel sits in a single cell of a dilute suspension (ε ≈ 0.9 once
// smoothed). The parcels then gain 1.8 mJ in 45 ms against 0.34 mJ of boundary work, and the energy budget
// stops the run naming smoothing as the remedy. (It ran until 2026-12 because the gas velocity u = R(F)/ε_c
// of those clamped cells held the parcels nearly still, 5e-5 J of kinetic energy against 8.6e-4 J when
// smoothed: engine/gas/FluxReconstruction.hpp.) Smoothed over one parcel diameter it runs, nothing leaves.
TEST(BadCellShapes, TallPrismNeedlesRunSmoothedAndAreExplainedWithout) {
    const double triangle = 0.001, inlet = 2.0;
    expectPrismMesh("tall_prisms", triangle, "2", 50.0);
    const auto gas = runPrisms("tall_prisms_no_parcels", triangle, "2", inlet, 0);
    stability::expectStable(gas, kMinVoidage, speedBound(kPrismHeight, inlet));
    const auto unsmoothed = runPrisms("tall_prisms", triangle, "2", inlet, 300);
    EXPECT_NE(unsmoothed.refusal.find("check: energy budget"), std::string::npos) << unsmoothed.refusal;
    EXPECT_NE(unsmoothed.refusal.find("coupling.smoothing"), std::string::npos) << unsmoothed.refusal;
    const auto smoothed = runPrisms("tall_prisms_smoothed", triangle, "2", inlet, 300,
                                    {"coupling.smoothing=\"diffusion\"", "coupling.bandwidth=0.003"});
    stability::expectStable(smoothed, kMinVoidage, speedBound(kPrismHeight, inlet));
    EXPECT_EQ(smoothed.parcels, 300) << "nothing leaves in 50 ms";
}
