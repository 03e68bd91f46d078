#pragma once
// What a Krylov solve is asked for and what it reports. The residual is the 2-norm of b - A x divided by
// the 2-norm of b (or, for b = 0, of diag(A) x0), so tolerances read the same on every mesh size.
#include "engine/gas/CellMatrix.hpp"

namespace cgdem::gas {

struct SolverControl {
    double tolerance = 1e-10;   // relative residual to reach
    int maxIterations = 1000;
    // Or stop once the residual has fallen by this factor from where the solve started (OpenFOAM's relTol),
    // in CG and BiCGSTAB alike: for the pressure solves of PISO's non-final correctors, whose fluxes the final
    // corrector replaces. 0: off.
    double reduction = 0.0;
};

struct SolveResult {
    int iterations = 0;
    double initialResidual = 0.0;
    double finalResidual = 0.0;
    bool converged = false;
};

// z = M^-1 r for a preconditioner M of a CellMatrix.
class Preconditioner {
public:
    virtual ~Preconditioner() = default;
    virtual void apply(const double* residual, double* result) const = 0;
};

// Diagonal (Jacobi) scaling: trivially parallel and deterministic.
class JacobiPreconditioner final : public Preconditioner {
public:
    explicit JacobiPreconditioner(const CellMatrix& matrix);
    void apply(const double* residual, double* result) const override;

private:
    ScalarField inverseDiagonal_;
};

double dot(const ScalarField& a, const ScalarField& b);   // deterministic for any thread count
// The scale residuals are measured against: |b|, or |diag(A) x| for a zero right-hand side, or 1.
double residualScale(const CellMatrix& matrix, const ScalarField& rhs, const ScalarField& x);

} // namespace cgdem::gas
