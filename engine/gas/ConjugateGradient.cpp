#include "engine/gas/ConjugateGradient.hpp"

#include <algorithm>
#include <cmath>

#include "engine/gas/DeterministicSum.hpp"

namespace cgdem::gas {

SolveResult solveConjugateGradient(const CellMatrix& matrix, const ScalarField& rhs, ScalarField& x,
                                   const Preconditioner& preconditioner, const SolverControl& control) {
    const Index n = matrix.rows();
    SolveResult result;
    ScalarField r(n), z(n), p(n), q(n);
    matrix.multiply(x.data(), q.data());
    parallelFor(n, [&](std::int64_t i) { r[i] = rhs[i] - q[i]; });
    const double norm = residualScale(matrix, rhs, x);
    double residual = std::sqrt(dot(r, r)) / norm;
    result.initialResidual = residual;
    const double target = std::max(control.tolerance, control.reduction * residual);
    if (residual <= target) {
        result.finalResidual = residual;
        result.converged = true;
        return result;
    }
    preconditioner.apply(r.data(), z.data());
    p = z;
    double rz = dot(r, z);
    for (int it = 1; it <= control.maxIterations; ++it) {
        matrix.multiply(p.data(), q.data());
        const double pq = dot(p, q);
        if (pq == 0.0) break;
        const double alpha = rz / pq;
        parallelFor(n, [&](std::int64_t i) {
            x[i] += alpha * p[i];
            r[i] -= alpha * q[i];
        });
        result.iterations = it;
        residual = std::sqrt(dot(r, r)) / norm;
        if (residual <= target) {
            result.converged = true;
            break;
        }
        preconditioner.apply(r.data(), z.data());
        const double rzNew = dot(r, z);
        const double beta = rzNew / rz;
        rz = rzNew;
        parallelFor(n, [&](std::int64_t i) { p[i] = z[i] + beta * p[i]; });
    }
    result.finalResidual = residual;
    return result;
}

} // namespace cgdem::gas
