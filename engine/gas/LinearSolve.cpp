#include "engine/gas/LinearSolve.hpp"

#include <cmath>

#include "engine/gas/DeterministicSum.hpp"

namespace cgdem::gas {

JacobiPreconditioner::JacobiPreconditioner(const CellMatrix& matrix) : inverseDiagonal_(matrix.diagonal.cwiseInverse()) {}

void JacobiPreconditioner::apply(const double* residual, double* result) const {
    parallelFor(inverseDiagonal_.size(), [&](std::int64_t c) { result[c] = inverseDiagonal_[c] * residual[c]; });
}

double residualScale(const CellMatrix& matrix, const ScalarField& rhs, const ScalarField& x) {
    double norm = std::sqrt(dot(rhs, rhs));
    if (norm == 0.0) {
        const ScalarField scaled = matrix.diagonal.cwiseProduct(x);
        norm = std::sqrt(dot(scaled, scaled));
    }
    return norm == 0.0 ? 1.0 : norm;
}

double dot(const ScalarField& a, const ScalarField& b) {
    const double* x = a.data();
    const double* y = b.data();
    return deterministicSum(a.size(), [&](std::int64_t i) { return x[i] * y[i]; });
}

} // namespace cgdem::gas
