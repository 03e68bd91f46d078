#include "engine/gas/BlockIncompleteCholesky.hpp"

#include <algorithm>

#include <tbb/parallel_for.h>

namespace cgdem::gas {

namespace {
template <class Body>
void forEachBlock(Index rows, Index rowsPerBlock, const Body& body) {
    const Index blocks = (rows + rowsPerBlock - 1) / rowsPerBlock;
    tbb::parallel_for(Index(0), blocks, [&](Index block) {
        const Index begin = block * rowsPerBlock;
        body(begin, std::min(rows, begin + rowsPerBlock));
    });
}
} // namespace

BlockIncompleteCholesky::BlockIncompleteCholesky(const CellMatrix& matrix, Index rowsPerBlock)
    : matrix_(matrix), rowsPerBlock_(std::max<Index>(rowsPerBlock, 1)), inverseDiagonal_(matrix.rows()) {
    const MatrixPattern& p = *matrix.pattern;
    forEachBlock(matrix.rows(), rowsPerBlock_, [&](Index begin, Index end) {
        for (Index c = begin; c < end; ++c) {
            double d = matrix.diagonal[c];
            for (Index e = p.rowStart[c]; e < p.rowStart[c + 1]; ++e) {
                const Index j = p.column[e];
                if (j >= begin && j < c) d -= matrix.offDiagonal[e] * matrix.offDiagonal[e] * inverseDiagonal_[j];
            }
            // A non-positive pivot (not expected for the M-matrix of the pressure Laplacian) falls back to
            // the Jacobi pivot instead of producing an indefinite preconditioner.
            inverseDiagonal_[c] = 1.0 / (d > 0.0 ? d : matrix.diagonal[c]);
        }
    });
}

void BlockIncompleteCholesky::apply(const double* residual, double* result) const {
    const MatrixPattern& p = *matrix_.pattern;
    const std::vector<double>& a = matrix_.offDiagonal;
    forEachBlock(matrix_.rows(), rowsPerBlock_, [&](Index begin, Index end) {
        // (D + L) y = r
        for (Index c = begin; c < end; ++c) {
            double sum = residual[c];
            for (Index e = p.rowStart[c]; e < p.rowStart[c + 1]; ++e) {
                const Index j = p.column[e];
                if (j >= begin && j < c) sum -= a[e] * result[j];
            }
            result[c] = sum * inverseDiagonal_[c];
        }
        // (D + L^T) z = D y
        for (Index c = end - 1; c >= begin; --c) {
            double sum = 0.0;
            for (Index e = p.rowStart[c]; e < p.rowStart[c + 1]; ++e) {
                const Index j = p.column[e];
                if (j > c && j < end) sum += a[e] * result[j];
            }
            result[c] -= sum * inverseDiagonal_[c];
        }
    });
}

} // namespace cgdem::gas
