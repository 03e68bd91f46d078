#pragma once
// Preconditioned BiCGSTAB (van der Vorst 1992; Saad Alg. 7.7 with right preconditioning) for the
// non-symmetric momentum equations.
#include "engine/gas/LinearSolve.hpp"

namespace cgdem::gas {

SolveResult solveBiCgStab(const CellMatrix& matrix, const ScalarField& rhs, ScalarField& x,
                          const Preconditioner& preconditioner, const SolverControl& control);

} // namespace cgdem::gas
