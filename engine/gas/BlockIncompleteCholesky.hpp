#pragma once
// Block diagonal-incomplete-Cholesky preconditioner (DIC, the zero-fill variant of Meijerink & van der
// Vorst 1977 that OpenFOAM uses for its pressure solves) for a symmetric CellMatrix:
//   M = (D + L) D^-1 (D + L^T),  D_c = a_cc - sum_{j < c} a_cj^2 / D_j,
// with L the strictly lower part of A. The factorisation is restricted to fixed blocks of consecutive
// rows (couplings between blocks are dropped), so that the blocks are factorised and solved in parallel
// while the result depends only on the matrix, never on the thread count.
#include <vector>

#include "engine/gas/LinearSolve.hpp"

namespace cgdem::gas {

class BlockIncompleteCholesky final : public Preconditioner {
public:
    // rowsPerBlock: block size; cells are numbered for locality (mesh renumbering), so consecutive rows
    // are near each other and a block keeps most of its couplings.
    explicit BlockIncompleteCholesky(const CellMatrix& matrix, Index rowsPerBlock = 8192);
    void apply(const double* residual, double* result) const override;

private:
    const CellMatrix& matrix_;
    Index rowsPerBlock_;
    std::vector<double> inverseDiagonal_;   // 1 / D_c
};

} // namespace cgdem::gas
