// A parcel exactly on a mesh vertex, edge and face. Point location is half-open on
// internal faces and decides points on shared faces, edges and vertices by simulation of simplicity
// (Edelsbrunner & Mücke 1990, mesh/PointLocator.hpp), so such a parcel must belong to exactly one cell:
// neither lost (no cell) nor counted twice (two cells). Checked for the centroid and divided voidage maps with
// smoothing none, on hexahedra, Kuhn tetrahedra and prisms (and jittered hexahedra and tetrahedra for vertices):
//   * the centre lies in exactly one cell, whatever the walk starts from;
//   * Σ V_k (1 − ε_k) = V_parcel to 1e-10 relative (the voidage identity), every ε
//     finite and in [ε_min, 1], nothing clamped;
//   * a short coupled run with the parcels held on those points (no gravity, gas at rest) keeps them there,
//     bit for bit, and the identity every step; with gravity and an upward gas flow they fall from there,
//     with every field finite and no parcel lost.
// The meshes have dyadic coordinates (a 1/16 m cube in 8 cells: every point a multiple of 2^-7 m), so the
// edge point (3a + b)/4, the triangle point (2a + b + c)/4 and the quadrilateral centre (a + b + c + d)/4 are
// exact in floating point and lie exactly on their entity: the test checks that with cross and triple
// products, which are exact for these coordinates, before it uses them.
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "../verification/CouplingTestSupport.hpp"
#include "StabilityRun.hpp"
#include "engine/coupling/CouplingSystem.hpp"
#include "engine/dem/DemSystem.hpp"

using namespace cgdem;
using coupling::test::Rig;

namespace {

using mesh::Vec3;
using mesh::Index;

constexpr double kMinVoidage = 0.35;   // [coupling] min_voidage default
constexpr double kSide = 0.0625;       // [m] 2^-4: the cube [0, kSide]^3
constexpr int kCells = 8;              // per side: spacing h = 2^-7 m = 7.8125 mm
constexpr double kH = kSide / kCells;

std::shared_ptr<const mesh::Mesh> dyadicBox(mesh::CellType type, double jitter = 0.0) {
    mesh::BoxSpec spec;
    spec.upper = Vec3::Constant(kSide);
    spec.cells = {kCells, kCells, kCells};
    spec.type = type;
    spec.jitter = jitter;
    spec.seed = 3;
    // The boundary names of the coupled case below (equal names merge into one group).
    spec.sideNames = {"walls", "walls", "walls", "walls", "inlet", "outlet"};
    return std::make_shared<const mesh::Mesh>(mesh::buildMesh(mesh::makeBoxMesh(spec)));
}

const char* typeName(mesh::CellType t) {
    return t == mesh::CellType::Hexa ? "hex" : t == mesh::CellType::Tetra ? "tet" : "prism";
}

// The point of the mesh at grid position (i, j, k) h (bitwise: unjittered points are exactly i h).
Index pointAt(int i, int j, int k) {
    return static_cast<Index>((k * (kCells + 1) + j) * (kCells + 1) + i);
}

std::vector<Index> cellsWithPoint(const mesh::Mesh& m, Index p) {
    std::vector<Index> cells;
    for (Index c = 0; c < m.nCells(); ++c)
        for (Index k = m.cellPointOffsets[c]; k < m.cellPointOffsets[c + 1]; ++k)
            if (m.cellPoints[k] == p) { cells.push_back(c); break; }
    return cells;
}

// The entities through point p: its edges (pairs of consecutive face points) and its internal faces.
struct Entity {
    std::string kind;   // "vertex", "edge", "face"
    Vec3 x;             // exactly on the entity
    int sharedBy = 0;   // cells holding the entity (all its points)
};

int cellsHolding(const mesh::Mesh& m, const std::vector<Index>& points) {
    int count = 0;
    for (Index c = 0; c < m.nCells(); ++c) {
        int found = 0;
        for (Index p : points)
            for (Index k = m.cellPointOffsets[c]; k < m.cellPointOffsets[c + 1]; ++k)
                if (m.cellPoints[k] == p) { ++found; break; }
        count += found == static_cast<int>(points.size());
    }
    return count;
}

// Number of non-zero components: 1 for an axis-aligned direction, 2 for a face diagonal, 3 for a body diagonal.
int obliqueness(const Vec3& v) { return (v.x() != 0.0) + (v.y() != 0.0) + (v.z() != 0.0); }

// The vertex p, the most oblique edge from p (a point at a quarter of it) and the most oblique internal face
// through p (a point inside it with weights 1/2, 1/4, 1/4, or the centre of a quadrilateral). Each is checked to
// lie exactly on its entity: the cross and triple products below are exact for these coordinates (integers
// of at most 8 bits times 2^-7 and 2^-9: products of three stay far below 53 bits).
std::vector<Entity> entitiesThrough(const mesh::Mesh& m, Index p) {
    std::vector<Entity> out;
    out.push_back({"vertex", m.points[p], static_cast<int>(cellsWithPoint(m, p).size())});
    Index bestEdge = -1, bestFace = -1;
    int edgeScore = -1, faceScore = -1;
    for (Index f = 0; f < m.nInternalFaces; ++f) {
        const Index b = m.facePointOffsets[f], n = m.facePointOffsets[f + 1] - b;
        for (Index q = 0; q < n; ++q) {
            if (m.facePoints[b + q] != p) continue;
            const Index other = m.facePoints[b + (q + 1) % n];
            if (const int s = obliqueness(m.points[other] - m.points[p]); s > edgeScore) { edgeScore = s; bestEdge = other; }
            if (const int s = obliqueness(m.faceAreas[f]); s > faceScore) { faceScore = s; bestFace = f; }
        }
    }
    const Vec3 a = m.points[p], e = m.points[bestEdge];
    const Vec3 onEdge = 0.75 * a + 0.25 * e;   // exact: dyadic coordinates
    EXPECT_EQ((e - a).cross(onEdge - a).norm(), 0.0) << "edge point exactly on the edge line";
    EXPECT_TRUE(onEdge != a && onEdge != e);
    out.push_back({"edge", onEdge, cellsHolding(m, {p, bestEdge})});

    const Index b = m.facePointOffsets[bestFace], n = m.facePointOffsets[bestFace + 1] - b;
    std::vector<Index> facePoints(m.facePoints.begin() + b, m.facePoints.begin() + b + n);
    Vec3 onFace = Vec3::Zero();
    if (n == 3) onFace = 0.5 * m.points[facePoints[0]] + 0.25 * m.points[facePoints[1]] + 0.25 * m.points[facePoints[2]];
    else for (Index q : facePoints) onFace += 0.25 * m.points[q];
    const Vec3 u = m.points[facePoints[1]] - m.points[facePoints[0]], v = m.points[facePoints[2]] - m.points[facePoints[0]];
    for (Index q : facePoints) EXPECT_EQ(u.cross(v).dot(m.points[q] - m.points[facePoints[0]]), 0.0) << "planar face";
    EXPECT_EQ(u.cross(v).dot(onFace - m.points[facePoints[0]]), 0.0) << "face point exactly in the face plane";
    out.push_back({"face", onFace, cellsHolding(m, facePoints)});
    return out;
}

double sphereVolume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }

// Everything the mapping must satisfy for one parcel of diameter d at x. `planar`: the cells tile space
// exactly (every face planar), so exactly one cell contains x by the containment rule.
void checkMapping(const std::shared_ptr<const mesh::Mesh>& m, const std::string& what, const Vec3& x, double d, bool planar) {
    for (auto model : {coupling::VoidageModel::Centroid, coupling::VoidageModel::Divided}) {
        const std::string label = what + (model == coupling::VoidageModel::Centroid ? " centroid" : " divided");
        coupling::CouplingSettings settings;
        settings.voidage = model;
        settings.smoothing = coupling::Smoothing::None;
        settings.minVoidage = kMinVoidage;
        Rig rig(m, settings);
        const Index cell = rig.locator.locate(x);
        ASSERT_GE(cell, 0) << label << ": not lost";
        if (planar) {
            int containing = 0;
            for (Index c = 0; c < m->nCells(); ++c) containing += rig.locator.contains(c, x);
            EXPECT_EQ(containing, 1) << label << ": exactly one cell";
        }
        // The answer does not depend on where the walk starts (each step's hint is the parcel's last cell).
        int hintDependent = 0;
        for (Index start = 0; start < m->nCells(); start += 7) hintDependent += rig.locator.locate(x, start) != cell;
        EXPECT_EQ(hintDependent, 0) << label << ": walks from other cells end elsewhere";

        dem::ParcelArrays parcels(false);
        coupling::test::addParcel(parcels, x, d, 1.0, 2500.0);
        rig.locate(parcels);
        ASSERT_EQ(parcels.cell[0], cell) << label;
        rig.coupling.mapVoidage(parcels);
        rig.coupling.smooth();
        rig.coupling.finishVoidage();
        const double vp = sphereVolume(0.5 * d);
        double solids = 0.0, fromVoidage = 0.0;
        int occupied = 0;
        for (Index k = 0; k < m->nCells(); ++k) {
            solids += rig.coupling.solids()[k];
            occupied += rig.coupling.solids()[k] > 0.0;
            const double e = rig.coupling.voidage()[k];
            ASSERT_TRUE(std::isfinite(e) && e >= kMinVoidage && e <= 1.0) << label << ": eps " << e << " in cell " << k;
            fromVoidage += m->cellVolumes[k] * (1.0 - e);
        }
        EXPECT_NEAR(solids, vp, 1e-10 * vp) << label;
        EXPECT_NEAR(fromVoidage, vp, 1e-10 * vp) << label << ": the voidage identity";
        EXPECT_EQ(rig.coupling.clampedCells(), 0) << label;
        if (model == coupling::VoidageModel::Centroid && rig.coupling.spreadCells() == 0) {
            EXPECT_EQ(occupied, 1) << label << ": the whole parcel in its one cell";
            EXPECT_EQ(rig.coupling.solids()[cell], vp) << label;
        }
        std::printf("  %-32s d/h %.2f: cell %d, %d cells hold solids, %lld spread, sum V(1-eps)/V_p - 1 = %.2e\n",
                    label.c_str(), d / kH, cell, occupied, rig.coupling.spreadCells(), fromVoidage / vp - 1.0);
    }
}

} // namespace

// Vertex, edge and face of interior cells, both voidage maps, parcels smaller (d = h/2) and larger (d = 1.5 h)
// than the cells (the larger one overfills a tetrahedron of volume h^3/6 under the centroid map and is spread).
TEST(ParcelOnMeshEntities, LocatedOnceAndVoidageIdentity) {
    for (auto type : {mesh::CellType::Hexa, mesh::CellType::Tetra, mesh::CellType::Prism}) {
        const auto m = dyadicBox(type);
        // The centre vertex (4, 4, 4) h and a vertex of the cells next to the wall x = 0, (1, 4, 4) h.
        for (Index p : {pointAt(4, 4, 4), pointAt(1, 4, 4)}) {
            const auto entities = entitiesThrough(*m, p);
            for (const Entity& e : entities) {
                const std::string what = std::string(typeName(type)) + " " + e.kind + " at " + std::to_string(e.x.x()) + "," +
                                         std::to_string(e.x.y()) + "," + std::to_string(e.x.z());
                std::printf("%s: shared by %d cells\n", what.c_str(), e.sharedBy);
                // The case is the one it claims: a vertex of 8 hexahedra, of many tetrahedra or prisms; an edge and
                // a face of at least two cells.
                if (e.kind == "vertex") {
                    EXPECT_GE(e.sharedBy, type == mesh::CellType::Hexa ? 8 : 6) << what;
                    if (type == mesh::CellType::Hexa) {
                        EXPECT_EQ(e.sharedBy, 8) << what;
                    }
                } else if (e.kind == "edge") {
                    EXPECT_GE(e.sharedBy, type == mesh::CellType::Hexa ? 4 : 3) << what;
                } else {
                    EXPECT_EQ(e.sharedBy, 2) << what;
                }
                for (double d : {0.5 * kH, 1.5 * kH}) checkMapping(m, what, e.x, d, true);
            }
        }
    }
}

// Jittered meshes: the vertex is still bitwise a mesh point. Interior points of the hexahedra are moved by up
// to 2 % of h (faces warped by a fraction of a percent of their size, a mild hexahedral mesh), those of the
// tetrahedra by up to 25 % (their faces stay planar). The locator replaces warped faces by their planes, which
// leave gaps and overlaps along edges (PointLocator.hpp) far wider than its gap tolerance of 1e-10 of a cell:
// exactly where a vertex parcel could be lost or counted twice.
constexpr double kHexJitter = 0.02, kTetJitter = 0.25;

TEST(ParcelOnMeshEntities, VertexOfJitteredCells) {
    for (auto type : {mesh::CellType::Hexa, mesh::CellType::Tetra}) {
        const auto m = dyadicBox(type, type == mesh::CellType::Hexa ? kHexJitter : kTetJitter);
        for (int i = 1; i < kCells; i += 2)
            for (int j = 1; j < kCells; j += 3) {
                const Index p = pointAt(i, j, 4);
                const std::string what = std::string("jittered ") + typeName(type) + " vertex " + std::to_string(i) + "," +
                                         std::to_string(j) + ",4";
                checkMapping(m, what, m->points[p], 0.5 * kH, type == mesh::CellType::Tetra);
            }
    }
}

namespace {

// A coupled case on the dyadic box: `count` glass parcels of d ≈ h/2 placed by fill, then moved onto mesh
// entities.
std::string coupledCase(const std::string& voidage, double inlet, const std::string& gravity, double end, int count = 3) {
    return "[case]\ngravity = " + gravity + "\n[mesh]\nfile = \"box.geo\"\n"
           "[boundary.inlet]\ntype = \"velocity_inlet\"\nnormal_velocity = " + std::to_string(inlet) + "\n"
           "[boundary.outlet]\ntype = \"pressure_outlet\"\n[boundary.walls]\ntype = \"wall\"\n"
           "[particles]\ndensity = 2523\ndiameter = " + std::to_string(0.5 * kH) + "\ncount = " + std::to_string(count) +
           "\ncount_of = \"parcels\"\n"
           "fill = \"box [0.01, 0.01, 0.01] [0.05, 0.05, 0.05]\"\nrestitution = 0.9\n"
           "[gas]\ndensity = 1.2\nviscosity = 1.8e-5\ndt = 1e-3\n"
           "[coupling]\ndrag = \"gidaspow\"\nvoidage = \"" + voidage + "\"\nsmoothing = \"none\"\n[time]\nend = " +
           std::to_string(end) + "\n";
}

struct CoupledOutcome {
    stability::Watch watch;
    std::vector<Vec3> start;   // where the parcels were put
    bool heldBitwise = true;   // every step, every parcel exactly where it was put
    double worstIdentity = 0.0;   // |Σ V (1 − ε) / Σ V_p − 1| over the steps
    long long clamped = 0;
};

// stability::run with the case's mesh replaced by `m` and the parcels moved onto `points` before the first step.
CoupledOutcome runOnPoints(const std::string& name, const std::string& toml, const std::shared_ptr<const mesh::Mesh>& m,
                           const std::vector<Vec3>& points) {
    CoupledOutcome out;
    out.start = points;
    stability::Watch& w = out.watch;
    const auto dir = stability::writeCase(name, toml, kSide, kSide);
    try {
        const CaseParams params = io::loadConfig(dir / "case.toml", {});
        graph::Simulation simulation(params, m);
        auto& state = simulation.state();
        dem::DemSystem* dem = state.find<dem::DemSystem>();
        const auto* coupled = state.find<coupling::CouplingSystem>();
        if (!dem || !coupled || dem->parcels.size() != points.size()) throw std::runtime_error("unexpected scene");
        for (std::size_t i = 0; i < points.size(); ++i) {
            dem->parcels.position[i] = points[i];
            dem->parcels.cell[i] = -1;
        }
        dem->computeForces();   // the forces (and neighbour and wall lists) of the new positions
        double vp = 0.0;
        for (double r : dem->parcels.radius) vp += sphereVolume(r);
        w.cells = m->nCells();
        w.dtGas = simulation.stepping().couplingDt;
        w.initialMass = stability::parcelMass(state);
        stability::inspect(state, w);
        simulation.run(params.time.end, [&](const graph::StepContext&) {
            stability::inspect(state, w);
            for (std::size_t i = 0; i < dem->parcels.size() && i < points.size(); ++i)
                out.heldBitwise &= dem->parcels.position[i] == points[dem->parcels.id[i]];
            double fromVoidage = 0.0;
            for (Index k = 0; k < m->nCells(); ++k) fromVoidage += m->cellVolumes[k] * (1.0 - coupled->voidage()[k]);
            out.worstIdentity = std::max(out.worstIdentity, std::abs(fromVoidage / vp - 1.0));
            out.clamped += coupled->clampedCells();
        });
        w.steps = state.step;
        w.parcels = stability::summaryCount(state, "parcels");
        w.inserted = stability::summaryCount(state, "conservation.parcels_inserted");
        w.exited = stability::summaryCount(state, "conservation.parcels_exited");
        w.lost = stability::summaryCount(state, "conservation.parcels_lost");
        w.gasImbalance = stability::summaryValue(state, "conservation.gas_mass_imbalance_rel");
    } catch (const std::exception& error) {
        w.refusal = error.what();
    }
    std::printf("[%s] cells %ld, steps %ld, eps [%.6g, %.6g], max |v| %.3g m/s, parcels %lld = %lld - %lld - %lld, "
                "gas imbalance %.3g, held bitwise %d, worst |sum V(1-eps)/V_p - 1| %.2e, clamped %lld%s%s\n",
                name.c_str(), w.cells, w.steps, w.minVoidage, w.maxVoidage, w.maxParcelSpeed, w.parcels, w.inserted, w.exited,
                w.lost, w.gasImbalance, out.heldBitwise, out.worstIdentity, out.clamped, w.refusal.empty() ? "" : ", refused: ",
                w.refusal.c_str());
    return out;
}

// A vertex, an edge and a face, through three vertices two cells apart, so the parcels do not touch.
std::vector<Vec3> threeEntities(const mesh::Mesh& m) {
    return {entitiesThrough(m, pointAt(4, 4, 4))[0].x, entitiesThrough(m, pointAt(2, 2, 4))[1].x,
            entitiesThrough(m, pointAt(6, 6, 4))[2].x};
}

void heldAndFalling(mesh::CellType type, const std::string& voidage) {
    const auto m = dyadicBox(type);
    const std::vector<Vec3> points = threeEntities(*m);
    const std::string tag = std::string(typeName(type)) + "_" + voidage;
    // Held: no gravity and no inflow, so no force acts and the parcels must stay exactly where they are put.
    // 20 gas steps of 1 ms (of some 30 DEM sub-steps each) map the same three positions every step.
    {
        const auto o = runOnPoints("held_" + tag, coupledCase(voidage, 0.0, "[0, 0, 0]", 0.02), m, points);
        stability::expectStable(o.watch, kMinVoidage, 1e-9);   // nothing moves: measured speed exactly 0
        EXPECT_EQ(o.watch.steps, 20);
        EXPECT_EQ(o.watch.parcels, 3);
        EXPECT_TRUE(o.heldBitwise) << "nothing pushes a parcel at rest in gas at rest";
        EXPECT_LT(o.worstIdentity, 1e-10) << "the voidage identity of the coupled run, every step";
        EXPECT_EQ(o.clamped, 0);
        EXPECT_LT(o.watch.minVoidage, 1.0) << "the parcels are seen by the gas";
    }
    // Falling: gravity and 0.5 m/s upward (U_mf of 3.9 mm glass is about 1.7 m/s, Wen & Yu 1966: they fall) for
    // 50 ms, a fall of about 12 mm from the three points. Speed bound: free fall over the time plus three
    // times the interstitial gas speed (as test_coupled_hard_cases.cpp).
    {
        const auto o = runOnPoints("falling_" + tag, coupledCase(voidage, 0.5, "[0, 0, -9.81]", 0.05), m, points);
        stability::expectStable(o.watch, kMinVoidage, 9.81 * 0.05 + 3.0 * 0.5 / kMinVoidage);
        EXPECT_EQ(o.watch.steps, 50);
        EXPECT_EQ(o.watch.parcels, 3);
        EXPECT_FALSE(o.heldBitwise) << "the case is the one it claims: they fell";
        EXPECT_LT(o.worstIdentity, 1e-10);
    }
}

} // namespace

TEST(ParcelOnMeshEntities, CoupledHexCentroid) { heldAndFalling(mesh::CellType::Hexa, "centroid"); }
TEST(ParcelOnMeshEntities, CoupledHexDivided) { heldAndFalling(mesh::CellType::Hexa, "divided"); }
TEST(ParcelOnMeshEntities, CoupledTetCentroid) { heldAndFalling(mesh::CellType::Tetra, "centroid"); }
TEST(ParcelOnMeshEntities, CoupledTetDivided) { heldAndFalling(mesh::CellType::Tetra, "divided"); }

// Every interior vertex of the mid-plane z = 4 h of the jittered hexahedra above (49 parcels of d = h/2, about
// h apart: no contacts), held as above. Each must be located every step, none counted lost.
TEST(ParcelOnMeshEntities, CoupledJitteredHexVertices) {
    const auto m = dyadicBox(mesh::CellType::Hexa, kHexJitter);
    std::vector<Vec3> points;
    for (int j = 1; j < kCells; ++j)
        for (int i = 1; i < kCells; ++i) points.push_back(m->points[pointAt(i, j, 4)]);
    const auto o = runOnPoints("held_jittered_hex", coupledCase("centroid", 0.0, "[0, 0, 0]", 0.01, 49), m, points);
    stability::expectStable(o.watch, kMinVoidage, 1e-9);   // nothing moves
    EXPECT_EQ(o.watch.steps, 10);
    EXPECT_EQ(o.watch.parcels, 49) << "a parcel on a vertex of warped hexahedra is not lost";
    EXPECT_TRUE(o.heldBitwise);
    EXPECT_LT(o.worstIdentity, 1e-10);
}
