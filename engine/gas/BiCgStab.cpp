#include "engine/gas/BiCgStab.hpp"

#include <algorithm>
#include <cmath>

#include "engine/gas/DeterministicSum.hpp"

namespace cgdem::gas {

SolveResult solveBiCgStab(const CellMatrix& matrix, const ScalarField& rhs, ScalarField& x,
                          const Preconditioner& preconditioner, const SolverControl& control) {
    const Index n = matrix.rows();
    SolveResult result;
    ScalarField r(n), rHat(n), p(n), v(n), s(n), t(n), pHat(n), sHat(n);
    matrix.multiply(x.data(), v.data());
    parallelFor(n, [&](std::int64_t i) { r[i] = rhs[i] - v[i]; });
    const double norm = residualScale(matrix, rhs, x);
    double residual = std::sqrt(dot(r, r)) / norm;
    result.initialResidual = residual;
    result.finalResidual = residual;
    const double target = std::max(control.tolerance, control.reduction * residual);
    if (residual <= target) {
        result.converged = true;
        return result;
    }
    rHat = r;
    double rho = 1.0, alpha = 1.0, omega = 1.0;
    p.setZero();
    v.setZero();
    for (int it = 1; it <= control.maxIterations; ++it) {
        const double rhoNew = dot(rHat, r);
        if (rhoNew == 0.0) break;
        const double beta = (rhoNew / rho) * (alpha / omega);
        rho = rhoNew;
        parallelFor(n, [&](std::int64_t i) { p[i] = r[i] + beta * (p[i] - omega * v[i]); });
        preconditioner.apply(p.data(), pHat.data());
        matrix.multiply(pHat.data(), v.data());
        const double rHatV = dot(rHat, v);
        if (rHatV == 0.0) break;
        alpha = rho / rHatV;
        parallelFor(n, [&](std::int64_t i) { s[i] = r[i] - alpha * v[i]; });
        result.iterations = it;
        const double sNorm = std::sqrt(dot(s, s)) / norm;
        if (sNorm <= target) {
            parallelFor(n, [&](std::int64_t i) { x[i] += alpha * pHat[i]; });
            residual = sNorm;
            result.converged = true;
            break;
        }
        preconditioner.apply(s.data(), sHat.data());
        matrix.multiply(sHat.data(), t.data());
        const double tt = dot(t, t);
        omega = tt > 0.0 ? dot(t, s) / tt : 0.0;
        parallelFor(n, [&](std::int64_t i) {
            x[i] += alpha * pHat[i] + omega * sHat[i];
            r[i] = s[i] - omega * t[i];
        });
        residual = std::sqrt(dot(r, r)) / norm;
        if (residual <= target) {
            result.converged = true;
            break;
        }
        if (omega == 0.0) break;
    }
    result.finalResidual = residual;
    return result;
}

} // namespace cgdem::gas
