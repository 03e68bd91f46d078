// Momentum equation of the gas (Model A, Zhou et al. 2010 set II), one matrix shared by the three components:
//   rho (c0 eps u - c1 eps^n u^n + c2 eps^{n-1} u^{n-1}) V / dt + sum_f rho F_f u_f
//     - sum_f eps_f mu_f (grad u)_f . S_f + K V u = S V [- (1 - eps) rho g V, Model B] - pc V grad p_rgh
// Convection is implicit upwind plus the deferred limited correction; diffusion implicit on the
// orthogonal part plus the deferred non-orthogonal part; the pressure gradient is added at solve time.
// mu_f is the gas viscosity, or with a turbulence model mu + mu_t on each face and the wall-function
// viscosity on walls (RealizableKEpsilon.hpp). The deferred non-orthogonal part carries the molecular
// viscosity only: with mu_t two or three orders above mu, the explicit correction of a tetrahedral mesh
// at a diffusion number mu_t dt / (rho h^2) >> 1 diverges within a few steps (measured on the stretched
// tetrahedra of tests/stability/test_gas_turbulence_bounded.cpp), so the turbulent stress is implicit and
// orthogonal only, first order on non-orthogonal faces.
#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/gas/BiCgStab.hpp"
#include "engine/gas/ConvectionScheme.hpp"
#include "engine/gas/DeterministicSum.hpp"
#include "engine/gas/GasSolver.hpp"
#include "engine/gas/GaussGradient.hpp"

namespace cgdem::gas {

void GasSolver::computeVelocityGradients() {
    const mesh::Mesh& m = *mesh_;
    std::vector<double> boundaryValues(m.nBoundaryFaces());
    for (int i = 0; i < 3; ++i) {
        for (mesh::Index b = 0; b < m.nBoundaryFaces(); ++b) boundaryValues[b] = state_.boundaryVelocity(b, i);
        velocityGradient_.compute(state_.velocity.col(i).data(), boundaryValues.data(), velocityGradients_[i],
                                  velocityHessians_[i]);
    }
}

void GasSolver::computeOldVelocityGradients(const TimeWeights& weights) {
    if (deltas_.skew.empty()) return;
    // ∇u^n: the first assembleMomentum of the step computed it already (the velocity is still u^n then, with
    // the same boundary values), so it is copied, not computed again.
    for (int i = 0; i < 3; ++i) oldVelocityGradients_[i] = velocityGradients_[i];
    if (weights.oldOld == 0.0) return;
    const mesh::Mesh& m = *mesh_;
    std::vector<double> boundaryValues(m.nBoundaryFaces());
    HessianField hessian;
    for (int i = 0; i < 3; ++i) {
        for (mesh::Index b = 0; b < m.nBoundaryFaces(); ++b) boundaryValues[b] = state_.boundaryVelocity(b, i);
        velocityGradient_.compute(state_.velocityOldOld.col(i).data(), boundaryValues.data(), oldOldVelocityGradients_[i], hessian);
    }
}

void GasSolver::assembleMomentum(double dt, const TimeWeights& weights, GasStepReport& report) {
    const mesh::Mesh& m = *mesh_;
    const double rho = settings_.density, viscosity = settings_.viscosity;
    const double* faceViscosity = turbulence_ ? turbulence_->fields().faceViscosity.data() : nullptr;
    computeVelocityGradients();
    const mesh::Index nInternal = m.nInternalFaces;
    std::vector<double> ownerRow(nInternal), neighbourRow(nInternal);
    VectorField faceExplicit(nInternal, 3);   // deferred flux out of the owner, per component [N]
    const VectorField& u = state_.velocity;
    parallelFor(nInternal, [&](std::int64_t f) {
        const mesh::Index owner = m.owner[f], neighbour = m.neighbour[f];
        const double mu = faceViscosity ? faceViscosity[f] : viscosity;
        const double massFlux = rho * state_.flux[f];
        const double diffusion = state_.faceVoidage[f] * mu * deltas_.orthogonal[f];
        ownerRow[f] = -diffusion - std::max(-massFlux, 0.0);
        neighbourRow[f] = -diffusion - std::max(massFlux, 0.0);
        const double w = m.faceWeights[f];
        const bool fromOwner = massFlux >= 0.0;
        const mesh::Index upwind = fromOwner ? owner : neighbour, downwind = fromOwner ? neighbour : owner;
        const Vec3 d = fromOwner ? deltas_.delta[f] : Vec3(-deltas_.delta[f]);
        const double linearShare = fromOwner ? 1.0 - w : w;
        for (int i = 0; i < 3; ++i) {
            const Vec3 gradUpwind = velocityGradients_[i].row(upwind).transpose();
            const double increment = limitedIncrement(settings_.convection, u(upwind, i), u(downwind, i),
                                                      gradUpwind.dot(d), linearShare);
            faceExplicit(f, i) = massFlux * increment -
                                 state_.faceVoidage[f] * viscosity *
                                     velocityGradient_.faceCorrection(static_cast<mesh::Index>(f), velocityGradients_[i], velocityHessians_[i]);
        }
    });
    momentum_.setOffDiagonal(ownerRow, neighbourRow);

    const bool modelB = settings_.model == MomentumModel::B;
    const double alpha = settings_.velocityRelaxation;
    std::vector<double> dominance(static_cast<std::size_t>(m.nCells()));
    parallelFor(m.nCells(), [&](std::int64_t c) {
        const double volume = m.cellVolumes[c];
        // The diagonal's time and exchange terms: positive, and what it would be without the faces, so the
        // diagonal over them measures how far convection and diffusion dominate (GasStepReport).
        const double ownTerms = rho * weights.current * state_.voidage[c] * volume / dt + state_.exchangeCoefficient[c] * volume;
        double diagonal = ownTerms;
        Vec3 source = rho * volume / dt *
                          (weights.old * state_.voidageOld[c] * state_.velocityOld.row(c).transpose() -
                           weights.oldOld * state_.voidageOldOld[c] * state_.velocityOldOld.row(c).transpose()) +
                      volume * state_.exchangeSource.row(c).transpose();
        if (modelB) source += (state_.voidage[c] - 1.0) * rho * volume * settings_.gravity;
        for (mesh::Index k = m.cellFaceOffsets[c]; k < m.cellFaceOffsets[c + 1]; ++k) {
            const mesh::Index f = m.cellFaces[k];
            if (m.isInternal(f)) {
                const bool owns = m.owner[f] == c;
                // The conservative form: the diagonal collects the outflow and diffusion of each face.
                diagonal -= owns ? neighbourRow[f] : ownerRow[f];
                const Vec3 deferred = faceExplicit.row(f).transpose();
                source += owns ? Vec3(-deferred) : deferred;
                continue;
            }
            const mesh::Index b = f - m.nInternalFaces;
            const double massFlux = rho * state_.flux[f];
            const Vec3 boundaryValue = state_.boundaryVelocity.row(b).transpose();
            if (!velocityBoundaryFaces_[b]) {   // pressure outlet: zero gradient, inflow takes the face value
                if (massFlux >= 0.0) diagonal += massFlux;
                else source -= massFlux * boundaryValue;
                continue;
            }
            const double mu = faceViscosity ? faceViscosity[f] : viscosity;
            const double diffusion = state_.faceVoidage[f] * mu * deltas_.orthogonal[f];
            diagonal += diffusion;
            source += (diffusion - massFlux) * boundaryValue;
            for (int i = 0; i < 3; ++i)
                source[i] += state_.faceVoidage[f] * viscosity * velocityGradient_.faceCorrection(f, velocityGradients_[i], velocityHessians_[i]);
        }
        if (alpha < 1.0) {
            source += (1.0 - alpha) / alpha * diagonal * u.row(c).transpose();
            diagonal /= alpha;
        }
        momentum_.diagonal[c] = diagonal;
        momentumSource_.row(c) = source.transpose();
        dominance[c] = diagonal / ownTerms;
    });
    // The first largest: the same for any thread count.
    if (dominance.empty()) return;
    const auto largest = std::max_element(dominance.begin(), dominance.end());
    report.momentumDominance = *largest;
    report.dominantCell = static_cast<long>(largest - dominance.begin());
}

void GasSolver::solveMomentum(GasStepReport& report) {
    const mesh::Mesh& m = *mesh_;
    pressureGradient_.compute(state_.pressure.data(), boundaryPressure_.data(), pressureGradientValues_, pressureHessian_);
    gaussGradient(m, deltas_, state_.pressure.data(), boundaryPressure_.data(), pressureGradientValues_, pressureForceGradient_);
    const JacobiPreconditioner preconditioner(momentum_);
    ScalarField rhs(m.nCells()), x(m.nCells());
    for (int i = 0; i < 3; ++i) {
        parallelFor(m.nCells(), [&](std::int64_t c) {
            rhs[c] = momentumSource_(c, i) - pressureCoefficient_[c] * m.cellVolumes[c] * pressureForceGradient_(c, i);
        });
        x = state_.velocity.col(i);
        const SolveResult result = solveBiCgStab(momentum_, rhs, x, preconditioner, settings_.momentumSolver);
        state_.velocity.col(i) = x;
        report.momentumIterations += result.iterations;
        report.converged = report.converged && result.converged;
        if (i == 0 && report.momentumResidual == 0.0) report.momentumResidual = result.initialResidual;
    }
    updateBoundaryConditions();
}

} // namespace cgdem::gas
