#include "mesh/PointLocator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace cgdem::mesh {
namespace {

// ---- Exact signs of sums of products (Shewchuk 1997): error-free transformations and an expansion -----

inline void twoSum(double a, double b, double& sum, double& error) {
    sum = a + b;
    const double bVirtual = sum - a;
    const double aVirtual = sum - bVirtual;
    error = (a - aVirtual) + (b - bVirtual);
}

inline void twoProduct(double a, double b, double& product, double& error) {
    product = a * b;
    error = std::fma(a, b, -product);
}

// A nonoverlapping expansion grown one double at a time (Grow-Expansion with zero elimination); its sign
// is the sign of its largest component.
class Expansion {
public:
    void add(double value) {
        double q = value;
        int kept = 0;
        for (int i = 0; i < size_; ++i) {
            double sum, error;
            twoSum(q, components_[i], sum, error);
            if (error != 0.0) components_[kept++] = error;
            q = sum;
        }
        if (q != 0.0) components_[kept++] = q;
        size_ = kept;
    }
    void addProduct(double sign, double a, double b) {
        double p, e;
        twoProduct(a, b, p, e);
        add(sign * p);
        add(sign * e);
    }
    void addTripleProduct(double sign, double a, double b, double c) {
        double p, e;
        twoProduct(a, b, p, e);
        double p1, e1, p2, e2;
        twoProduct(p, c, p1, e1);
        twoProduct(e, c, p2, e2);
        add(sign * p1);
        add(sign * e1);
        add(sign * p2);
        add(sign * e2);
    }
    int sign() const { return size_ == 0 ? 0 : (components_[size_ - 1] > 0.0 ? 1 : -1); }

private:
    std::array<double, 128> components_{};
    int size_ = 0;
};

int signOf(double v) { return (v > 0.0) - (v < 0.0); }

void addDet3(Expansion& sum, double sign, const Vec3& p, const Vec3& q, const Vec3& r) {
    sum.addTripleProduct(sign, p[0], q[1], r[2]);
    sum.addTripleProduct(-sign, p[0], q[2], r[1]);
    sum.addTripleProduct(-sign, p[1], q[0], r[2]);
    sum.addTripleProduct(sign, p[1], q[2], r[0]);
    sum.addTripleProduct(sign, p[2], q[0], r[1]);
    sum.addTripleProduct(-sign, p[2], q[1], r[0]);
}

// Exact sign of (x - a) . ((b - a) x (c - a)) = det[b - a; c - a; x - a]; multilinearity expands it into
// determinants of the raw coordinates (the terms with a repeated row vanish).
int exactOrientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& x) {
    Expansion sum;
    addDet3(sum, 1.0, b, c, x);
    addDet3(sum, -1.0, a, c, x);
    addDet3(sum, -1.0, b, a, x);
    addDet3(sum, -1.0, b, c, a);
    return sum.sign();
}

// Exact sign of component i of (b - a) x (c - a).
int exactNormalComponent(const Vec3& a, const Vec3& b, const Vec3& c, int i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    Expansion sum;
    sum.addProduct(1.0, b[j], c[k]);
    sum.addProduct(-1.0, b[k], c[j]);
    sum.addProduct(-1.0, b[j], a[k]);
    sum.addProduct(1.0, b[k], a[j]);
    sum.addProduct(-1.0, a[j], c[k]);
    sum.addProduct(1.0, a[k], c[j]);
    return sum.sign();
}

// A floating-point result whose magnitude exceeds this fraction of the sum of the magnitudes of its terms
// has the right sign (Shewchuk's orient3d bound is 7.8e-16; this leaves a wide margin).
constexpr double kFilter = 1e-14;

// Bins per cell of the background grid (at most 2^24 bins in all). On a 100k-cell jittered tet box one bin
// per cell lists ~26 candidates per bin (a tetrahedron's box holds about six tetrahedra); four or eight
// bins per cell only bring that to 18 or 15 and were not faster (tests/bench/bench_point_location.cpp).
constexpr double kBinsPerCell = 1.0;

// Largest deviation of a face's points from its plane (centre, area vector) [m].
double faceWarp(const Mesh& mesh, Index f) {
    const Index begin = mesh.facePointOffsets[f], end = mesh.facePointOffsets[f + 1];
    if (end - begin == 3) return 0.0;
    const double area = mesh.faceAreas[f].norm();
    if (area <= 0.0) return 0.0;
    const Vec3 normal = mesh.faceAreas[f] / area;
    double warp = 0.0;
    for (Index k = begin; k < end; ++k)
        warp = std::max(warp, std::abs((mesh.points[mesh.facePoints[k]] - mesh.faceCentres[f]).dot(normal)));
    // Rounding of the centre alone: a planar face stays planar.
    return warp > 1e-12 * std::sqrt(area) ? warp : 0.0;
}

} // namespace

PointLocator::PointLocator(const Mesh& mesh) : mesh_(mesh) {
    const Index nCells = mesh.nCells();
    const Index nFaces = mesh.nFaces();
    faceWarp_.resize(nFaces);
    tbb::parallel_for(Index(0), nFaces, [&](Index f) { faceWarp_[f] = faceWarp(mesh, f); });
    const std::vector<double>& warp = faceWarp_;
    // The plane of a triangle, and of a planar quadrilateral, through three of its own points: the test
    // is then exact on the face's points themselves (a mesh vertex is exactly on every face plane through
    // it), where the plane through the rounded centre misses them by ~1e-16 and lets a vertex of a prism
    // box lie in two cells. The largest of the four corner triangles, if it keeps the face's orientation.
    facePlanePoints_.assign(nFaces, {-1, -1, -1});
    tbb::parallel_for(Index(0), nFaces, [&](Index f) {
        const Index begin = mesh.facePointOffsets[f], n = mesh.facePointOffsets[f + 1] - begin;
        const Index* p = mesh.facePoints.data() + begin;
        if (n == 3) {
            facePlanePoints_[f] = {p[0], p[1], p[2]};
            return;
        }
        if (n != 4 || warp[f] > 0.0) return;
        double best = 0.0;
        for (Index k = 0; k < 4; ++k) {
            const Index a = p[(k + 3) % 4], b = p[k], c = p[(k + 1) % 4];
            const Vec3 normal = (mesh.points[c] - mesh.points[b]).cross(mesh.points[a] - mesh.points[b]);
            const double alignment = normal.dot(mesh.faceAreas[f]);
            if (alignment > best) {
                best = alignment;
                facePlanePoints_[f] = {b, c, a};
            }
        }
    });

    cellLower_.resize(nCells);
    cellUpper_.resize(nCells);
    cellScale_.resize(nCells);
    std::vector<std::uint8_t> cellWarped(nCells, 0);
    tbb::parallel_for(Index(0), nCells, [&](Index c) {
        Vec3 lower = Vec3::Constant(std::numeric_limits<double>::infinity());
        Vec3 upper = -lower;
        for (Index k = mesh.cellPointOffsets[c]; k < mesh.cellPointOffsets[c + 1]; ++k) {
            lower = lower.cwiseMin(mesh.points[mesh.cellPoints[k]]);
            upper = upper.cwiseMax(mesh.points[mesh.cellPoints[k]]);
        }
        double cellWarp = 0.0;
        for (Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) cellWarp = std::max(cellWarp, warp[mesh.cellFaces[k]]);
        cellWarped[c] = cellWarp > 0.0;
        // The half-spaces of warped face planes reach a little beyond the points; a planar cell lies in
        // its points' box exactly.
        const double margin = 10.0 * cellWarp;
        cellLower_[c] = lower.array() - margin;
        cellUpper_[c] = upper.array() + margin;
        cellScale_[c] = std::cbrt(std::abs(mesh.cellVolumes[c]));
    });

    // The walk's answer is unique (hence the grid's) unless a cell sharing a point with it has a warped face.
    walkTrusted_.assign(nCells, 1);
    if (std::any_of(cellWarped.begin(), cellWarped.end(), [](std::uint8_t w) { return w != 0; })) {
        std::vector<std::uint8_t> pointNearWarp(mesh.nPoints(), 0);
        for (Index c = 0; c < nCells; ++c)
            if (cellWarped[c])
                for (Index k = mesh.cellPointOffsets[c]; k < mesh.cellPointOffsets[c + 1]; ++k) pointNearWarp[mesh.cellPoints[k]] = 1;
        tbb::parallel_for(Index(0), nCells, [&](Index c) {
            for (Index k = mesh.cellPointOffsets[c]; k < mesh.cellPointOffsets[c + 1]; ++k)
                if (pointNearWarp[mesh.cellPoints[k]]) walkTrusted_[c] = 0;
        });
    }

    // Background grid over the bounding box of all cell boxes: kBinsPerCell bins per cell, at most 2^24 bins.
    Vec3 lower = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 upper = -lower;
    for (Index c = 0; c < nCells; ++c) {
        lower = lower.cwiseMin(cellLower_[c]);
        upper = upper.cwiseMax(cellUpper_[c]);
    }
    if (nCells == 0) lower = upper = Vec3::Zero();
    perturbationCentre_ = 0.5 * (lower + upper);
    gridLower_ = lower;
    const Vec3 extent = (upper - lower).cwiseMax(Vec3::Constant(1e-300));
    const double targetBins = std::clamp(kBinsPerCell * static_cast<double>(nCells), 1.0, 16777216.0);
    double binSize = std::cbrt(extent.prod() / targetBins);
    for (int attempt = 0; attempt < 64; ++attempt) {
        double total = 1.0;
        for (int axis = 0; axis < 3; ++axis) {
            bins_[axis] = static_cast<int>(std::clamp(std::ceil(extent[axis] / binSize), 1.0, 1e6));
            total *= bins_[axis];
        }
        if (total <= 2.0 * targetBins) break;
        binSize *= 1.25;
    }
    for (int axis = 0; axis < 3; ++axis) inverseBinSize_[axis] = bins_[axis] / extent[axis];

    // Cells per bin as CSR, cells ascending within each bin (filled in cell order).
    const Index nBins = bins_[0] * bins_[1] * bins_[2];
    std::vector<std::array<int, 6>> ranges(nCells);
    tbb::parallel_for(Index(0), nCells, [&](Index c) {
        const auto lo = binOf(cellLower_[c]);
        const auto hi = binOf(cellUpper_[c]);
        ranges[c] = {lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]};
    });
    binOffsets_.assign(nBins + 1, 0);
    auto forEachBin = [&](Index c, auto&& visit) {
        const auto& r = ranges[c];
        for (int k = r[2]; k <= r[5]; ++k)
            for (int j = r[1]; j <= r[4]; ++j)
                for (int i = r[0]; i <= r[3]; ++i) visit((k * bins_[1] + j) * bins_[0] + i);
    };
    for (Index c = 0; c < nCells; ++c) forEachBin(c, [&](Index bin) { ++binOffsets_[bin + 1]; });
    for (Index b = 0; b < nBins; ++b) binOffsets_[b + 1] += binOffsets_[b];
    binCells_.resize(binOffsets_[nBins]);
    std::vector<Index> fill(binOffsets_.begin(), binOffsets_.end() - 1);
    for (Index c = 0; c < nCells; ++c) forEachBin(c, [&](Index bin) { binCells_[fill[bin]++] = c; });
}

double PointLocator::meanCandidatesPerBin() const {
    return static_cast<double>(binCells_.size()) / std::max<std::size_t>(binOffsets_.size() - 1, 1);
}

std::array<int, 3> PointLocator::binOf(const Vec3& x) const {
    // Monotone in x (subtraction and multiplication by a positive constant round monotonically), so a point
    // inside a cell's box falls in one of the bins listing the cell.
    std::array<int, 3> bin;
    for (int axis = 0; axis < 3; ++axis) {
        const double t = std::floor((x[axis] - gridLower_[axis]) * inverseBinSize_[axis]);
        bin[axis] = static_cast<int>(std::clamp(t, 0.0, static_cast<double>(bins_[axis] - 1)));
    }
    return bin;
}

PointLocator::FaceSide PointLocator::faceSide(Index face, const Vec3& x) const {
    const auto& plane = facePlanePoints_[face];
    if (plane[0] >= 0) {
        const Vec3& a = mesh_.points[plane[0]];
        const Vec3& b = mesh_.points[plane[1]];
        const Vec3& c = mesh_.points[plane[2]];
        const Vec3 u = b - a, v = c - a, w = x - a;
        const Vec3 normal = u.cross(v);
        const double s = w.dot(normal);
        const double permanent = std::abs(w[0]) * (std::abs(u[1] * v[2]) + std::abs(u[2] * v[1])) +
                                 std::abs(w[1]) * (std::abs(u[2] * v[0]) + std::abs(u[0] * v[2])) +
                                 std::abs(w[2]) * (std::abs(u[0] * v[1]) + std::abs(u[1] * v[0]));
        const double normalLength = normal.norm();
        const double distance = normalLength > 0.0 ? s / normalLength : 0.0;
        if (std::abs(s) > kFilter * permanent) return {signOf(s), distance};
        return {exactOrientation(a, b, c, x), distance};
    }
    const Vec3& centre = mesh_.faceCentres[face];
    const Vec3& area = mesh_.faceAreas[face];
    const Vec3 w = x - centre;
    const double s = w.dot(area);
    const double permanent = std::abs(w[0] * area[0]) + std::abs(w[1] * area[1]) + std::abs(w[2] * area[2]);
    const double areaLength = area.norm();
    const double distance = areaLength > 0.0 ? s / areaLength : 0.0;
    if (std::abs(s) > kFilter * permanent) return {signOf(s), distance};
    Expansion sum;
    for (int i = 0; i < 3; ++i) {
        sum.addProduct(1.0, x[i], area[i]);
        sum.addProduct(-1.0, centre[i], area[i]);
    }
    return {sum.sign(), distance};
}

int PointLocator::perturbedSign(Index face, const Vec3& x, const FaceSide& side) const {
    if (side.sign != 0) return side.sign;
    const auto& plane = facePlanePoints_[face];
    for (int i = 0; i < 3; ++i) {
        const double direction = x[i] < perturbationCentre_[i] ? 1.0 : -1.0;
        int component;
        if (plane[0] >= 0) {
            const Vec3& a = mesh_.points[plane[0]];
            const Vec3& b = mesh_.points[plane[1]];
            const Vec3& c = mesh_.points[plane[2]];
            component = exactNormalComponent(a, b, c, i);
        } else {
            component = signOf(mesh_.faceAreas[face][i]);
        }
        if (component != 0) return component * static_cast<int>(direction);
    }
    return 1;   // a zero area vector: no plane to be on; treat as outside the owner
}

bool PointLocator::claims(Index cell, Index face, const Vec3& x, double* violation) const {
    const FaceSide side = faceSide(face, x);
    const bool ownerSide = mesh_.owner[face] == cell;
    const double outward = ownerSide ? side.distance : -side.distance;
    if (violation) *violation = std::max(outward, 0.0) / std::max(cellScale_[cell], 1e-300);
    if (!mesh_.isInternal(face)) return side.sign <= 0;
    const int sign = perturbedSign(face, x, side);
    return ownerSide ? sign < 0 : sign > 0;
}

bool PointLocator::inBox(Index cell, const Vec3& x) const {
    return (x.array() >= cellLower_[cell].array()).all() && (x.array() <= cellUpper_[cell].array()).all();
}

bool PointLocator::contains(Index cell, const Vec3& x) const {
    if (!inBox(cell, x)) return false;
    for (Index k = mesh_.cellFaceOffsets[cell]; k < mesh_.cellFaceOffsets[cell + 1]; ++k)
        if (!claims(cell, mesh_.cellFaces[k], x, nullptr)) return false;
    return true;
}

double PointLocator::violation(Index cell, const Vec3& x) const {
    const double scale = std::max(cellScale_[cell], 1e-300);
    const Vec3 outside = (cellLower_[cell] - x).cwiseMax(x - cellUpper_[cell]).cwiseMax(Vec3::Zero());
    double worst = outside.maxCoeff() / scale;
    for (Index k = mesh_.cellFaceOffsets[cell]; k < mesh_.cellFaceOffsets[cell + 1]; ++k) {
        const Index face = mesh_.cellFaces[k];
        double v = 0.0;
        if (claims(cell, face, x, &v)) continue;
        // A point on the true (bilinear) surface of a warped face is at most the warp from its plane; twice
        // that covers the gaps along the edges of warped cells (a vertex of 2 %-jittered hexahedra misses
        // every one of its cells by up to the warp). Planar faces allow nothing beyond rounding.
        worst = std::max(worst, std::max(v - 2.0 * faceWarp_[face] / scale, 0.0));
    }
    return worst;
}

Index PointLocator::gridLocate(const Vec3& x) const {
    if (mesh_.nCells() == 0 || !x.allFinite()) return -1;
    const auto bin = binOf(x);
    const Index b = (bin[2] * bins_[1] + bin[1]) * bins_[0] + bin[0];
    const Index begin = binOffsets_[b], end = binOffsets_[b + 1];
    for (Index k = begin; k < end; ++k)
        if (contains(binCells_[k], x)) return binCells_[k];
    // No cell claims x: a sliver between face planes, or just outside the boundary.
    Index best = -1;
    double bestViolation = std::numeric_limits<double>::infinity();
    for (Index k = begin; k < end; ++k) {
        const Index cell = binCells_[k];
        const double v = violation(cell, x);
        if (v <= kGapTolerance && v < bestViolation) {
            best = cell;
            bestViolation = v;
        }
    }
    return best;
}

Index PointLocator::walk(const Vec3& x, Index start) const {
    std::array<Index, kMaxWalkSteps> visited;
    Index cell = start;
    for (int step = 0; step < kMaxWalkSteps; ++step) {
        for (int i = 0; i < step; ++i)
            if (visited[i] == cell) return -1;   // a loop around a vertex: let the grid decide
        visited[step] = cell;
        Index exit = -1;
        double exitViolation = -1.0;
        for (Index k = mesh_.cellFaceOffsets[cell]; k < mesh_.cellFaceOffsets[cell + 1]; ++k) {
            const Index face = mesh_.cellFaces[k];
            double v = 0.0;
            if (!claims(cell, face, x, &v) && v > exitViolation) {
                exit = face;
                exitViolation = v;
            }
        }
        if (exit < 0) return inBox(cell, x) ? cell : -1;
        if (!mesh_.isInternal(exit)) return -1;
        cell = mesh_.owner[exit] == cell ? mesh_.neighbour[exit] : mesh_.owner[exit];
    }
    return -1;
}

Index PointLocator::locate(const Vec3& x, Index hint) const {
    if (hint >= 0 && hint < mesh_.nCells() && x.allFinite()) {
        const Index found = walk(x, hint);
        if (found >= 0 && walkTrusted_[found]) return found;
    }
    return gridLocate(x);
}

void PointLocator::locateAll(const std::vector<Vec3>& points, std::vector<Index>& cells) const {
    const std::size_t n = points.size();
    if (cells.size() != n) cells.assign(n, -1);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& range) {
        Index previous = -1;
        for (std::size_t i = range.begin(); i < range.end(); ++i) {
            // The point's own cell if it has one, else its predecessor's (points are often sorted in space);
            // the result does not depend on the hint, so neither on the partition.
            const Index hint = cells[i] >= 0 ? cells[i] : previous;
            cells[i] = locate(points[i], hint);
            if (cells[i] >= 0) previous = cells[i];
        }
    });
}

} // namespace cgdem::mesh
