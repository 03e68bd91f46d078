#pragma once
// Preconditioned conjugate gradients (Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., Alg. 9.1)
// for the symmetric positive (semi-)definite pressure equation.
#include "engine/gas/LinearSolve.hpp"

namespace cgdem::gas {

// Solves A x = b starting from x. A singular (pure Neumann) A is fine when b is consistent.
SolveResult solveConjugateGradient(const CellMatrix& matrix, const ScalarField& rhs, ScalarField& x,
                                   const Preconditioner& preconditioner, const SolverControl& control);

} // namespace cgdem::gas
