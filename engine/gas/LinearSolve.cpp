#include "engine/gas/LinearSolve.hpp"

#include "engine/gas/DeterministicSum.hpp"

namespace cgdem::gas {

JacobiPreconditioner::JacobiPreconditioner(const CellMatrix& matrix) : inverseDiagonal_(matrix.diagonal.cwiseInverse()) {}

void JacobiPreconditioner::apply(const double* residual, double* result) const {
    parallelFor(inverseDiagonal_.size(), [&](std::int64_t c) { result[c] = inverseDiagonal_[c] * residual[c]; });
}

double dot(const ScalarField& a, const ScalarField& b) {
    const double* x = a.data();
    const double* y = b.data();
    return deterministicSum(a.size(), [&](std::int64_t i) { return x[i] * y[i]; });
}

} // namespace cgdem::gas
