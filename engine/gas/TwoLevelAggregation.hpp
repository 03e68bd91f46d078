#pragma once
// Two-level aggregation preconditioner for the symmetric pressure equation: a symmetric V(1,1) cycle with
// the block incomplete Cholesky (BlockIncompleteCholesky.hpp) as smoother and an exact solve of the
// Galerkin coarse matrix A_c = Pᵀ A P, P the piecewise-constant prolongation over aggregates of cells
// (the METIS clusters of mesh/CellClusters.hpp: compact, face-connected, deterministic):
//   z₁ = S r,  z₂ = z₁ + P A_c⁻¹ Pᵀ (r − A z₁),  z = z₂ + S (r − A z₂).
// With S symmetric the cycle is a symmetric operator, so it preconditions conjugate gradients
// (two-grid theory: Vaněk, Mandel & Brezina 1996 for smoothed aggregation; plain aggregation as used
// here is Notay 2010's coarse space without the recursion). The smoother removes the oscillatory error,
// the coarse solve the smooth error that single-level preconditioners leave for O(1/h) iterations, so the
// iteration count no longer grows with the mesh (measured in tests/bench/bench_gas_step.cpp).
// All sums run in a fixed order (per aggregate over its ascending members; the coarse factorisation is
// serial), so the result does not depend on the thread count.
#include <memory>
#include <vector>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "engine/gas/BlockIncompleteCholesky.hpp"
#include "mesh/CellClusters.hpp"

namespace cgdem::gas {

class TwoLevelAggregation final : public Preconditioner {
public:
    // aggregates: one cluster id per cell of the matrix's mesh; must outlive the preconditioner.
    TwoLevelAggregation(const CellMatrix& matrix, const mesh::CellClusters& aggregates);
    void apply(const double* residual, double* result) const override;

private:
    const CellMatrix& matrix_;
    const mesh::CellClusters& aggregates_;
    BlockIncompleteCholesky smoother_;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> coarse_;
    mutable std::vector<double> product_, correction_;
    mutable Eigen::VectorXd coarseResidual_;
};

} // namespace cgdem::gas
