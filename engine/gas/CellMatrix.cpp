#include "engine/gas/CellMatrix.hpp"

#include "engine/gas/DeterministicSum.hpp"

namespace cgdem::gas {

std::shared_ptr<const MatrixPattern> MatrixPattern::fromMesh(const mesh::Mesh& mesh) {
    auto pattern = std::make_shared<MatrixPattern>();
    const Index nCells = mesh.nCells();
    pattern->rowStart.assign(static_cast<std::size_t>(nCells) + 1, 0);
    for (Index c = 0; c < nCells; ++c) {
        Index count = 0;
        for (Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k)
            if (mesh.isInternal(mesh.cellFaces[k])) ++count;
        pattern->rowStart[c + 1] = pattern->rowStart[c] + count;
    }
    const Index entries = pattern->rowStart[nCells];
    pattern->column.resize(entries);
    pattern->face.resize(entries);
    pattern->ownerRow.resize(entries);
    pattern->ownerEntry.assign(mesh.nInternalFaces, -1);
    pattern->neighbourEntry.assign(mesh.nInternalFaces, -1);
    for (Index c = 0; c < nCells; ++c) {
        Index entry = pattern->rowStart[c];
        for (Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) {
            const Index f = mesh.cellFaces[k];
            if (!mesh.isInternal(f)) continue;
            const bool owns = mesh.owner[f] == c;
            pattern->column[entry] = owns ? mesh.neighbour[f] : mesh.owner[f];
            pattern->face[entry] = f;
            pattern->ownerRow[entry] = owns ? 1 : 0;
            (owns ? pattern->ownerEntry : pattern->neighbourEntry)[f] = entry;
            ++entry;
        }
    }
    return pattern;
}

std::size_t MatrixPattern::memoryBytes() const {
    return sizeof(Index) * (rowStart.size() + column.size() + face.size() + ownerEntry.size() + neighbourEntry.size()) +
           ownerRow.size();
}

CellMatrix::CellMatrix(std::shared_ptr<const MatrixPattern> matrixPattern)
    : pattern(std::move(matrixPattern)), diagonal(ScalarField::Zero(pattern->rows())),
      offDiagonal(pattern->column.size(), 0.0) {}

void CellMatrix::setOffDiagonal(const std::vector<double>& ownerRowCoefficient,
                                const std::vector<double>& neighbourRowCoefficient) {
    const MatrixPattern& p = *pattern;
    parallelFor(static_cast<std::int64_t>(p.ownerEntry.size()), [&](std::int64_t f) {
        offDiagonal[p.ownerEntry[f]] = ownerRowCoefficient[f];
        offDiagonal[p.neighbourEntry[f]] = neighbourRowCoefficient[f];
    });
}

void CellMatrix::multiply(const double* x, double* y) const {
    const MatrixPattern& p = *pattern;
    parallelFor(rows(), [&](std::int64_t c) {
        double sum = diagonal[c] * x[c];
        for (Index e = p.rowStart[c]; e < p.rowStart[c + 1]; ++e) sum += offDiagonal[e] * x[p.column[e]];
        y[c] = sum;
    });
}

void CellMatrix::multiplyOffDiagonal(const double* x, double* y) const {
    const MatrixPattern& p = *pattern;
    parallelFor(rows(), [&](std::int64_t c) {
        double sum = 0.0;
        for (Index e = p.rowStart[c]; e < p.rowStart[c + 1]; ++e) sum += offDiagonal[e] * x[p.column[e]];
        y[c] = sum;
    });
}

std::size_t CellMatrix::memoryBytes() const {
    return sizeof(double) * (static_cast<std::size_t>(diagonal.size()) + offDiagonal.size());
}

} // namespace cgdem::gas
