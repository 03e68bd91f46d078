#pragma once
// Diffusion smoothing of the solids fraction (Sun & Xiao 2015, "Diffusion-based coarse graining in hybrid
// continuum–discrete solvers", Int. J. Multiphase Flow 72): solve ∂φ/∂τ = D ∇²φ over a
// pseudo-time T with zero flux through every boundary face, which convolves φ with a Gaussian of
// bandwidth b = √(4 D T). Implicit Euler in a few pseudo-steps (unconditionally stable on any mesh);
// the FV Laplacian uses the two-point flux D |S_f| / |x_N − x_P| (non-orthogonal correction is not needed
// for a smoothing kernel). The operator's columns sum to V/Δτ, so Σ φ V is conserved up to the solver
// residual; the result is rescaled by the exact ratio of the sums, so it holds to rounding.
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <vector>

#include "mesh/Mesh.hpp"

namespace cgdem::coupling {

class DiffusionSmoothing {
public:
    static constexpr int kPseudoSteps = 4;
    DiffusionSmoothing(const mesh::Mesh& mesh, double bandwidth);
    // Smooths the solids volumes S_k = φ_k V_k in place.
    void smooth(std::vector<double>& solids) const;
    double bandwidth() const { return bandwidth_; }

private:
    const mesh::Mesh& mesh_;
    double bandwidth_;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> factor_;   // (V/Δτ + D L), factorised once
    std::vector<double> massOverStep_;
};

} // namespace cgdem::coupling
