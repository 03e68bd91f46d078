#pragma once
// Which cell holds a point: parcels are located every coupling step, so a walk from the parcel's previous
// cell answers most queries in a few face tests, and a uniform background grid answers the rest. Both give
// the same cell for every point, bit for bit.
//
// Containment rule (every point belongs to at most one cell, decided from each face's own data so the
// two sides of a face always agree):
//  * Each face is a plane with a side test s(x): for a triangle, the sign of the orientation
//    (x - a) . ((b - a) x (c - a)) of its points a, b, c, evaluated exactly (floating-point filter with an
//    exact expansion-arithmetic fallback, Shewchuk 1997, "Adaptive precision floating-point arithmetic and
//    fast robust geometric predicates"); a planar quadrilateral is tested the same way on three of its
//    points; a warped one by the plane through the face centre x_f with the area vector S_f,
//    s = (x - x_f) . S_f, also evaluated exactly on the stored doubles. S_f points out of the owner, so
//    s < 0 is the owner's side.
//  * Internal faces are half-open. A point exactly on an internal face plane (s == 0) is assigned as if it
//    were moved by an infinitesimal displacement eps * (sx, sy*eps, sz*eps^2) (simulation of simplicity,
//    Edelsbrunner & Muecke 1990), with each sign pointing from the point towards the centre of the mesh
//    bounding box. Unlike the plain "on the face belongs to the neighbour" rule, this is also unique on
//    edges and vertices shared by many cells, and on an axis-aligned boundary the displacement points
//    into the domain, so boundary edges and vertices are unique too.
//  * Boundary faces are inclusive (s <= 0 is inside): points on the mesh boundary are inside.
//  * A cell also requires the point to lie in its bounding box, enlarged by ten times the warp of its
//    faces (zero for planar faces), so the grid's candidate lists are complete by construction.
// With planar faces (all tetrahedral meshes, box-like hexahedral meshes) cells tile space exactly and every
// point of the closed domain is in exactly one cell. Warped quadrilaterals are replaced by their planes, so
// slivers of gap or overlap of the order of the warp appear along edges: a point in a gap goes to the
// candidate cell with the smallest normalised violation if that is below kGapTolerance, where a warped face
// is only violated beyond twice its warp (else outside), a
// point in an overlap to the lowest-numbered cell that contains it; the walk is not trusted next to warped
// faces and defers to the grid there.
//
// The locator keeps a reference to the mesh, which must outlive it.
#include <array>
#include <vector>

#include "mesh/Mesh.hpp"

namespace cgdem::mesh {

class PointLocator {
public:
    // Largest face-plane violation, as a fraction of the cell's length scale V^(1/3), still accepted for a
    // point that no cell contains; a warped face counts as violated only beyond twice its warp (the gaps
    // between the planar approximations of warped faces).
    static constexpr double kGapTolerance = 1e-10;
    // Most faces a walk crosses before it gives up and asks the grid.
    static constexpr int kMaxWalkSteps = 64;

    explicit PointLocator(const Mesh& mesh);

    // The cell containing x, or -1 if x is outside the mesh. The hint (a nearby cell, e.g. where the point
    // was last step) only makes it faster; the answer does not depend on it.
    Index locate(const Vec3& x, Index hint = -1) const;
    // The containment rule above for one cell.
    bool contains(Index cell, const Vec3& x) const;
    // Locates all points in parallel. If cells has the size of points on entry, its entries are used as
    // hints (e.g. the parcels' cells from the previous step; -1 for none); on return cells[i] is the cell
    // of points[i] or -1.
    void locateAll(const std::vector<Vec3>& points, std::vector<Index>& cells) const;

    std::array<int, 3> binCounts() const { return bins_; }
    // Mean number of candidate cells listed per bin (a measure of the grid's work per query).
    double meanCandidatesPerBin() const;

private:
    struct FaceSide {
        int sign;          // exact sign of s: -1, 0, +1
        double distance;   // s / |S_f| in floating point [m]
    };
    FaceSide faceSide(Index face, const Vec3& x) const;
    // Sign of s after the symbolic displacement described above: never zero.
    int perturbedSign(Index face, const Vec3& x, const FaceSide& side) const;
    // True if the cell's own side of face (owner or neighbour) claims x.
    bool claims(Index cell, Index face, const Vec3& x, double* violation) const;
    bool inBox(Index cell, const Vec3& x) const;
    // Largest normalised violation of x over the cell's faces and box (0 if it contains x).
    double violation(Index cell, const Vec3& x) const;
    std::array<int, 3> binOf(const Vec3& x) const;
    Index gridLocate(const Vec3& x) const;
    // Cell found by walking from start, or -1 if the walk failed.
    Index walk(const Vec3& x, Index start) const;

    const Mesh& mesh_;
    Vec3 perturbationCentre_;
    Vec3 gridLower_;
    Vec3 inverseBinSize_;
    std::array<int, 3> bins_{1, 1, 1};
    std::vector<Index> binOffsets_;
    std::vector<Index> binCells_;
    std::vector<Vec3> cellLower_, cellUpper_;
    std::vector<double> cellScale_;
    std::vector<double> faceWarp_;   // largest distance of a face's points from its plane [m], 0 if planar
    std::vector<std::array<Index, 3>> facePlanePoints_;   // three points spanning a planar face, or -1
    std::vector<std::uint8_t> walkTrusted_;
};

} // namespace cgdem::mesh
