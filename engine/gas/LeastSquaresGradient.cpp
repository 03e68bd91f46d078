#include "engine/gas/LeastSquaresGradient.hpp"

#include <Eigen/Dense>
#include <algorithm>

#include "engine/gas/DeterministicSum.hpp"

namespace cgdem::gas {

namespace {

using Vector9 = Eigen::Matrix<double, 9, 1>;
using Matrix9 = Eigen::Matrix<double, 9, 9>;

// Monomials of the scaled offset s = r / h: phi - phi_P ~ g . s + 1/2 s^T H s (in units of h).
Vector9 monomials(const Vec3& s) {
    Vector9 f;
    f << s.x(), s.y(), s.z(), 0.5 * s.x() * s.x(), 0.5 * s.y() * s.y(), 0.5 * s.z() * s.z(), s.x() * s.y(),
        s.x() * s.z(), s.y() * s.z();
    return f;
}

// Index of (i, j), i <= j, in the packed upper triangle of a 9 x 9 matrix.
constexpr int packed(int i, int j) { return i * 9 - i * (i - 1) / 2 + (j - i); }

// Point -> items (cells or faces) as CSR.
void invert(const std::vector<mesh::Index>& offsets, const std::vector<mesh::Index>& points, mesh::Index nItems,
            mesh::Index nPoints, const std::vector<char>* keep, std::vector<mesh::Index>& outOffsets,
            std::vector<mesh::Index>& outItems) {
    outOffsets.assign(nPoints + 1, 0);
    for (mesh::Index item = 0; item < nItems; ++item)
        if (!keep || (*keep)[item])
            for (mesh::Index k = offsets[item]; k < offsets[item + 1]; ++k) ++outOffsets[points[k] + 1];
    for (mesh::Index p = 0; p < nPoints; ++p) outOffsets[p + 1] += outOffsets[p];
    outItems.resize(outOffsets[nPoints]);
    std::vector<mesh::Index> fill(outOffsets.begin(), outOffsets.end() - 1);
    for (mesh::Index item = 0; item < nItems; ++item)
        if (!keep || (*keep)[item])
            for (mesh::Index k = offsets[item]; k < offsets[item + 1]; ++k) outItems[fill[points[k]]++] = item;
}

} // namespace

LeastSquaresGradient::LeastSquaresGradient(const mesh::Mesh& mesh, const FaceDeltas& deltas,
                                           const std::vector<char>& useBoundaryFace, GradientOrder order)
    : mesh_(mesh), deltas_(deltas), useBoundaryFace_(useBoundaryFace), order_(order), inverse_(mesh.nCells()) {
    parallelFor(mesh.nCells(), [&](std::int64_t c) { buildLinear(static_cast<mesh::Index>(c)); });
    if (order_ == GradientOrder::Linear) return;

    const mesh::Index nCells = mesh.nCells();
    std::vector<mesh::Index> pointCellOffsets, pointCells, pointFaceOffsets, pointFaces;
    invert(mesh.cellPointOffsets, mesh.cellPoints, nCells, mesh.nPoints(), nullptr, pointCellOffsets, pointCells);
    // Boundary faces with a value, by point (face indices relative to the first boundary face).
    std::vector<mesh::Index> boundaryOffsets(mesh.nBoundaryFaces() + 1);
    for (mesh::Index b = 0; b <= mesh.nBoundaryFaces(); ++b)
        boundaryOffsets[b] = mesh.facePointOffsets[mesh.nInternalFaces + b] - mesh.facePointOffsets[mesh.nInternalFaces];
    const std::vector<mesh::Index> boundaryPoints(mesh.facePoints.begin() + mesh.facePointOffsets[mesh.nInternalFaces],
                                                  mesh.facePoints.end());
    invert(boundaryOffsets, boundaryPoints, mesh.nBoundaryFaces(), mesh.nPoints(), &useBoundaryFace_, pointFaceOffsets,
           pointFaces);

    quadratic_.assign(nCells, 0);
    normalInverse_.resize(nCells);
    lengthScale_.resize(nCells);
    std::vector<std::vector<mesh::Index>> cells(nCells), faces(nCells);
    parallelFor(nCells, [&](std::int64_t c) {
        quadratic_[c] = buildQuadratic(static_cast<mesh::Index>(c), pointCellOffsets, pointCells, pointFaceOffsets,
                                       pointFaces, cells[c], faces[c]);
    });
    stencilCellOffsets_.assign(nCells + 1, 0);
    stencilFaceOffsets_.assign(nCells + 1, 0);
    for (mesh::Index c = 0; c < nCells; ++c) {
        stencilCellOffsets_[c + 1] = stencilCellOffsets_[c] + static_cast<mesh::Index>(cells[c].size());
        stencilFaceOffsets_[c + 1] = stencilFaceOffsets_[c] + static_cast<mesh::Index>(faces[c].size());
    }
    stencilCells_.reserve(stencilCellOffsets_[nCells]);
    stencilFaces_.reserve(stencilFaceOffsets_[nCells]);
    for (mesh::Index c = 0; c < nCells; ++c) {
        stencilCells_.insert(stencilCells_.end(), cells[c].begin(), cells[c].end());
        stencilFaces_.insert(stencilFaces_.end(), faces[c].begin(), faces[c].end());
    }
}

void LeastSquaresGradient::buildLinear(mesh::Index c) {
    const mesh::Mesh& mesh = mesh_;
    Eigen::Matrix3d moments = Eigen::Matrix3d::Zero();
    for (mesh::Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) {
        const mesh::Index f = mesh.cellFaces[k];
        if (!mesh.isInternal(f) && !useBoundaryFace_[f - mesh.nInternalFaces]) continue;
        const Vec3& d = deltas_.delta[f];
        moments += d * d.transpose() / d.squaredNorm();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(moments, Eigen::EigenvaluesOnly);
    if (eigen.eigenvalues()(0) < 1e-6 * eigen.eigenvalues()(2)) {
        // Too few neighbours to fix all three components: add the zero normal gradient of the left-out
        // boundary faces as constraints.
        for (mesh::Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) {
            const mesh::Index f = mesh.cellFaces[k];
            if (mesh.isInternal(f) || useBoundaryFace_[f - mesh.nInternalFaces]) continue;
            const Vec3 n = mesh.faceAreas[f].normalized();
            moments += n * n.transpose();
        }
    }
    const Eigen::Matrix3d inverse = moments.inverse();
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) inverse_[c][3 * i + j] = inverse(i, j);
}

bool LeastSquaresGradient::buildQuadratic(mesh::Index c, const std::vector<mesh::Index>& pointCellOffsets,
                                          const std::vector<mesh::Index>& pointCells,
                                          const std::vector<mesh::Index>& pointFaceOffsets,
                                          const std::vector<mesh::Index>& pointFaces, std::vector<mesh::Index>& cells,
                                          std::vector<mesh::Index>& faces) {
    const mesh::Mesh& mesh = mesh_;
    for (mesh::Index k = mesh.cellPointOffsets[c]; k < mesh.cellPointOffsets[c + 1]; ++k) {
        const mesh::Index p = mesh.cellPoints[k];
        for (mesh::Index q = pointCellOffsets[p]; q < pointCellOffsets[p + 1]; ++q)
            if (pointCells[q] != c) cells.push_back(pointCells[q]);
        for (mesh::Index q = pointFaceOffsets[p]; q < pointFaceOffsets[p + 1]; ++q) faces.push_back(pointFaces[q]);
    }
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());

    const double h = std::cbrt(mesh.cellVolumes[c]);
    lengthScale_[c] = h;
    const Vec3& centre = mesh.cellCentres[c];
    Matrix9 normal = Matrix9::Zero();
    const auto add = [&](const Vec3& point) {
        const Vec3 s = (point - centre) / h;
        const Vector9 f = monomials(s);
        normal.selfadjointView<Eigen::Upper>().rankUpdate(f, 1.0 / s.squaredNorm());
    };
    for (mesh::Index n : cells) add(mesh.cellCentres[n]);
    for (mesh::Index b : faces) add(mesh.faceCentres[mesh.nInternalFaces + b]);
    const Matrix9 full = normal.selfadjointView<Eigen::Upper>();
    Eigen::SelfAdjointEigenSolver<Matrix9> eigen(full, Eigen::EigenvaluesOnly);
    // Fewer than ~12 well-spread points (a corner cell of a coarse mesh): keep the linear fit.
    if (cells.size() + faces.size() < 12 || !(eigen.eigenvalues()(0) > 1e-8 * eigen.eigenvalues()(8))) {
        cells.clear();
        faces.clear();
        return false;
    }
    const Matrix9 inverse = full.inverse();
    for (int i = 0; i < 9; ++i)
        for (int j = i; j < 9; ++j) normalInverse_[c][packed(i, j)] = inverse(i, j);
    return true;
}

void LeastSquaresGradient::compute(const double* cellValues, const double* boundaryValues, VectorField& gradient,
                                   HessianField& hessian) const {
    const mesh::Mesh& mesh = mesh_;
    gradient.resize(mesh.nCells(), 3);
    // Cells that fall back to the linear fit keep a zero Hessian; in linear order nobody reads it.
    if (order_ == GradientOrder::Quadratic) hessian.setZero(mesh.nCells(), 6);
    parallelFor(mesh.nCells(), [&](std::int64_t c) {
        if (order_ == GradientOrder::Quadratic && quadratic_[c]) {
            const double h = lengthScale_[c];
            const Vec3& centre = mesh.cellCentres[c];
            Vector9 sum = Vector9::Zero();
            const auto add = [&](const Vec3& point, double value) {
                const Vec3 s = (point - centre) / h;
                sum += monomials(s) * ((value - cellValues[c]) / s.squaredNorm());
            };
            for (mesh::Index k = stencilCellOffsets_[c]; k < stencilCellOffsets_[c + 1]; ++k)
                add(mesh.cellCentres[stencilCells_[k]], cellValues[stencilCells_[k]]);
            for (mesh::Index k = stencilFaceOffsets_[c]; k < stencilFaceOffsets_[c + 1]; ++k) {
                const mesh::Index b = stencilFaces_[k];
                add(mesh.faceCentres[mesh.nInternalFaces + b], boundaryValues[b]);
            }
            const auto& m = normalInverse_[c];
            Vector9 x = Vector9::Zero();
            for (int i = 0; i < 9; ++i)
                for (int j = 0; j < 9; ++j) x[i] += m[i <= j ? packed(i, j) : packed(j, i)] * sum[j];
            for (int i = 0; i < 3; ++i) gradient(c, i) = x[i] / h;
            for (int i = 0; i < 6; ++i) hessian(c, i) = x[3 + i] / (h * h);
            return;
        }
        Vec3 sum = Vec3::Zero();
        for (mesh::Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) {
            const mesh::Index f = mesh.cellFaces[k];
            double difference;
            Vec3 d = deltas_.delta[f];
            if (mesh.isInternal(f)) {
                const bool owns = mesh.owner[f] == c;
                difference = cellValues[owns ? mesh.neighbour[f] : mesh.owner[f]] - cellValues[c];
                if (!owns) d = -d;
            } else {
                const mesh::Index b = f - mesh.nInternalFaces;
                if (!useBoundaryFace_[b]) continue;
                difference = boundaryValues[b] - cellValues[c];
            }
            sum += d * (difference / d.squaredNorm());
        }
        const auto& m = inverse_[c];
        gradient(c, 0) = m[0] * sum[0] + m[1] * sum[1] + m[2] * sum[2];
        gradient(c, 1) = m[3] * sum[0] + m[4] * sum[1] + m[5] * sum[2];
        gradient(c, 2) = m[6] * sum[0] + m[7] * sum[1] + m[8] * sum[2];
    });
}

namespace {
// Gradient of the cell's quadratic fit at offset r from its centre.
Vec3 gradientAt(const VectorField& gradient, const HessianField& hessian, mesh::Index c, const Vec3& r) {
    const auto H = hessian.row(c);
    return Vec3(gradient(c, 0) + H[0] * r.x() + H[3] * r.y() + H[4] * r.z(),
                gradient(c, 1) + H[3] * r.x() + H[1] * r.y() + H[5] * r.z(),
                gradient(c, 2) + H[4] * r.x() + H[5] * r.y() + H[2] * r.z());
}
} // namespace

double LeastSquaresGradient::faceCorrection(mesh::Index f, const VectorField& gradient, const HessianField& hessian) const {
    const mesh::Mesh& mesh = mesh_;
    const mesh::Index owner = mesh.owner[f];
    const Vec3& area = mesh.faceAreas[f];
    const Vec3& d = deltas_.delta[f];
    const Vec3 ownerOffset = mesh.faceCentres[f] - mesh.cellCentres[owner];
    if (!mesh.isInternal(f)) {
        if (order_ == GradientOrder::Linear) return deltas_.correction[f].dot(gradient.row(owner).transpose());
        return area.dot(gradientAt(gradient, hessian, owner, ownerOffset)) -
               deltas_.orthogonal[f] * d.dot(gradientAt(gradient, hessian, owner, 0.5 * d));
    }
    const mesh::Index neighbour = mesh.neighbour[f];
    const double w = mesh.faceWeights[f];
    if (order_ == GradientOrder::Linear)
        return deltas_.correction[f].dot(w * gradient.row(owner).transpose() + (1.0 - w) * gradient.row(neighbour).transpose());
    const Vec3 neighbourOffset = mesh.faceCentres[f] - mesh.cellCentres[neighbour];
    const Vec3 atFace = w * gradientAt(gradient, hessian, owner, ownerOffset) +
                        (1.0 - w) * gradientAt(gradient, hessian, neighbour, neighbourOffset);
    const Vec3 atMidpoint =
        0.5 * (gradientAt(gradient, hessian, owner, 0.5 * d) + gradientAt(gradient, hessian, neighbour, -0.5 * d));
    return area.dot(atFace) - deltas_.orthogonal[f] * d.dot(atMidpoint);
}

std::size_t LeastSquaresGradient::memoryBytes() const {
    return inverse_.size() * sizeof(inverse_[0]) + useBoundaryFace_.size() + quadratic_.size() +
           normalInverse_.size() * sizeof(normalInverse_[0]) + lengthScale_.size() * sizeof(double) +
           sizeof(mesh::Index) * (stencilCellOffsets_.size() + stencilCells_.size() + stencilFaceOffsets_.size() +
                                  stencilFaces_.size());
}

} // namespace cgdem::gas
