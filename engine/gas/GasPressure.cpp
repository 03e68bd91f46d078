// PISO pressure correction (Issa 1986, J. Comput. Phys. 62, 40) for the volume-averaged equations.
// With a_P the momentum diagonal and H the off-diagonal and source terms, u = HbyA - pc rA grad p with
// HbyA = H / a_P, rA = V / a_P and pc = eps (Model A) or 1. The face flux is interpolated Rhie-Chow style,
//   F_f = eps_f [HbyA_f . S_f + ddtCorr_f] - eps_f (pc rA)_f (grad p)_f . S_f,
// where (grad p)_f . S_f is the compact two-point difference plus the deferred non-orthogonal part, and
// continuity sum_f F_f = -V d(eps)/dt gives the pressure equation. ddtCorr replaces the interpolated old
// velocity in HbyA_f by the old face flux (OpenFOAM fvcDdtPhiCorr), so that the converged flux does not
// depend on the time step and no checkerboard grows at small dt.
//
// The pressure force (momentum source and velocity update) is the Gauss gradient of p (GaussGradient.hpp),
// the negative transpose of the divergence of interpolated velocities, and not the least-squares gradient.
// On cells without pairs of opposite faces (prisms, tetrahedra) the continuity equation's truncation error
// alternates between neighbouring cells; the pressure answers with a grid-scale mode of amplitude O(h)
// that the Gauss sum does not see, while a least-squares fit turns it into a smooth bias that the
// velocity inherits. Measured on the manufactured solution of tests/verification/test_gas_manufactured.cpp:
// prisms 6/12/24 went from orders 1.98, 1.17 to 2.25, 2.30; Kuhn tetrahedra 5/10/20 (with the skewness
// correction of HbyA_f below) reach 1.70, 1.96.
#include <algorithm>
#include <cmath>
#include <memory>

#include "engine/gas/BlockIncompleteCholesky.hpp"
#include "engine/gas/ConjugateGradient.hpp"
#include "engine/gas/DeterministicSum.hpp"
#include "engine/gas/GasSolver.hpp"
#include "engine/gas/GaussGradient.hpp"
#include "engine/gas/TwoLevelAggregation.hpp"

namespace cgdem::gas {

void GasSolver::correctPressure(double dt, const TimeWeights& weights, bool finalCorrector, GasStepReport& report) {
    const mesh::Mesh& m = *mesh_;
    const mesh::Index nCells = m.nCells(), nInternal = m.nInternalFaces, nBoundary = m.nBoundaryFaces();
    const double rho = settings_.density;

    // HbyA and rA from the current velocity.
    VectorField hByA(nCells, 3);
    ScalarField offDiagonalProduct(nCells), component(nCells);
    for (int i = 0; i < 3; ++i) {
        component = state_.velocity.col(i);
        momentum_.multiplyOffDiagonal(component.data(), offDiagonalProduct.data());
        parallelFor(nCells, [&](std::int64_t c) {
            hByA(c, i) = (momentumSource_(c, i) - offDiagonalProduct[c]) / momentum_.diagonal[c];
        });
    }
    ScalarField rA(nCells), diffusivity(nCells);
    parallelFor(nCells, [&](std::int64_t c) {
        rA[c] = m.cellVolumes[c] / momentum_.diagonal[c];
        diffusivity[c] = pressureCoefficient_[c] * rA[c];
    });

    // Predicted fluxes F* and face coefficients of the pressure Laplacian. HbyA is interpolated to the face
    // with the linear weights scaled by the local part of the diagonal, L = rho eps / dt + K per volume:
    //   HbyA_f = [w L_P HbyA_P + (1 - w) L_N HbyA_N] / [w L_P + (1 - w) L_N].
    // Where K jumps (edge of a porous zone) this is the face momentum balance L_f u_f = h_f - pc grad p of
    // the two cells, so a uniform flow through the jump stays uniform, where plain linear interpolation
    // would push a spurious flux through the interface. The neighbour coefficients (viscous, convective)
    // stay out of the weights: they vary by O(1) from cell to cell on a tetrahedral mesh, and weighting by
    // them would make the face velocity, and so the solution, first order.
    ScalarField perVolumeDiagonal(nCells), localDiagonal(nCells);
    parallelFor(nCells, [&](std::int64_t c) {
        perVolumeDiagonal[c] = momentum_.diagonal[c] / m.cellVolumes[c];
        localDiagonal[c] = rho * weights.current * state_.voidage[c] / dt + state_.exchangeCoefficient[c];
    });
    const bool modelA = settings_.model == MomentumModel::A;
    const bool skewed = !deltas_.skew.empty();
    std::vector<double> predicted(m.nFaces()), faceDiffusivity(m.nFaces(), 0.0), coefficient(nInternal);
    parallelFor(nInternal, [&](std::int64_t f) {
        const mesh::Index owner = m.owner[f], neighbour = m.neighbour[f];
        const double w = m.faceWeights[f];
        const Vec3 area = m.faceAreas[f];
        const double eps = state_.faceVoidage[f];
        const double aFace = w * perVolumeDiagonal[owner] + (1.0 - w) * perVolumeDiagonal[neighbour];
        const double ownerShare = w * localDiagonal[owner] / (w * localDiagonal[owner] + (1.0 - w) * localDiagonal[neighbour]);
        const Vec3 hByAFace = ownerShare * hByA.row(owner).transpose() + (1.0 - ownerShare) * hByA.row(neighbour).transpose();
        // On a skewed face (tetrahedra) the linear interpolation is exact at x_f', not at the face centre:
        // without the correction the flux divergence of a linear velocity field is off by O(1).
        const auto skewPart = [&](const VectorField* gradients) {
            double sum = 0.0;
            for (int i = 0; i < 3; ++i)
                sum += area[i] * deltas_.skew[f].dot(w * gradients[i].row(owner).transpose() +
                                                     (1.0 - w) * gradients[i].row(neighbour).transpose());
            return sum;
        };
        // The old face velocity that ddtCorr replaces by the old flux, interpolated as the flux was: with the
        // skewness part of its own time level. Without it the old flux's skewness part stays in ddtCorr and
        // the new one is added on top, step after step; a pure-gas column on the semi-circular hex mesh of
        // cases/psri_semicircular (30 mm) then diverged within 0.1 s at any time step
        // (tests/stability/test_gas_skewed_column.cpp).
        const auto oldFace = [&](const VectorField& velocity, const ScalarField& voidage, const VectorField* gradients) {
            double face = (w * voidage[owner] * velocity.row(owner) + (1.0 - w) * voidage[neighbour] * velocity.row(neighbour))
                              .dot(area.transpose());
            if (skewed) face += (w * voidage[owner] + (1.0 - w) * voidage[neighbour]) * skewPart(gradients);
            return face;
        };
        double ddtCorrection = weights.old * (state_.fluxOld[f] - oldFace(state_.velocityOld, state_.voidageOld, oldVelocityGradients_));
        if (weights.oldOld != 0.0)
            ddtCorrection -= weights.oldOld * (state_.fluxOldOld[f] -
                                               oldFace(state_.velocityOldOld, state_.voidageOldOld, oldOldVelocityGradients_));
        ddtCorrection *= rho / (dt * aFace);
        const double skewCorrection = skewed ? skewPart(velocityGradients_) : 0.0;
        predicted[f] = eps * (hByAFace.dot(area) + ddtCorrection + skewCorrection);
        faceDiffusivity[f] = eps * (modelA ? eps : 1.0) / aFace;
        coefficient[f] = faceDiffusivity[f] * deltas_.orthogonal[f];
    });
    parallelFor(nBoundary, [&](std::int64_t b) {
        const mesh::Index f = nInternal + static_cast<mesh::Index>(b);
        if (pressureBoundaryFaces_[b]) {
            const mesh::Index owner = m.owner[f];
            predicted[f] = state_.faceVoidage[f] * hByA.row(owner).dot(m.faceAreas[f].transpose());
            faceDiffusivity[f] = state_.faceVoidage[f] * (modelA ? state_.faceVoidage[f] : 1.0) * rA[owner];
        } else {
            predicted[f] = state_.flux[f];   // fixed by the velocity condition
        }
    });

    const auto updateFluxBoundaryPressure = [&] {
        parallelFor(nBoundary, [&](std::int64_t b) {
            if (pressureBoundaryFaces_[b]) return;
            const mesh::Index f = nInternal + static_cast<mesh::Index>(b);
            const mesh::Index owner = m.owner[f];
            const double eps = state_.faceVoidage[f];
            const double boundaryDiffusivity = eps * (modelA ? eps : 1.0) * rA[owner];
            // F_b = eps_b HbyA_P . S - D_b [orth (p_b - p_P) + correction], with the lagged gradient.
            const double normalGradientTimesArea =
                (eps * hByA.row(owner).dot(m.faceAreas[f].transpose()) - state_.flux[f]) / boundaryDiffusivity -
                pressureGradient_.faceCorrection(f, pressureGradientValues_, pressureHessian_);
            boundaryPressure_[b] = state_.pressure[owner] + normalGradientTimesArea / deltas_.orthogonal[f];
        });
    };

    // The matrix: M p = rhs with M the negative Laplacian (symmetric positive semi-definite).
    std::vector<double> offDiagonal(nInternal);
    parallelFor(nInternal, [&](std::int64_t f) { offDiagonal[f] = -coefficient[f]; });
    pressureEquation_.setOffDiagonal(offDiagonal, offDiagonal);
    parallelFor(nCells, [&](std::int64_t c) {
        double diagonal = 0.0;
        for (mesh::Index k = m.cellFaceOffsets[c]; k < m.cellFaceOffsets[c + 1]; ++k) {
            const mesh::Index f = m.cellFaces[k];
            if (m.isInternal(f)) diagonal += coefficient[f];
            else if (pressureBoundaryFaces_[f - nInternal]) diagonal += faceDiffusivity[f] * deltas_.orthogonal[f];
        }
        pressureEquation_.diagonal[c] = diagonal;
    });
    // Without a pressure outlet the level of p is free: fix it at cell 0 (the right-hand side is
    // consistent because the boundary fluxes are fixed and balance d(eps)/dt).
    if (!boundary_.hasPressureOutlet()) pressureEquation_.diagonal[0] *= 2.0;

    std::unique_ptr<Preconditioner> preconditioner;
    if (settings_.pressurePreconditioner == PressurePreconditioner::TwoLevelAggregation)
        preconditioner = std::make_unique<TwoLevelAggregation>(pressureEquation_, *pressureAggregates_);
    else if (settings_.pressurePreconditioner == PressurePreconditioner::BlockIncompleteCholesky)
        preconditioner = std::make_unique<BlockIncompleteCholesky>(pressureEquation_);
    else
        preconditioner = std::make_unique<JacobiPreconditioner>(pressureEquation_);
    ScalarField rhs(nCells);
    // The explicit non-orthogonal part of each face gradient, shared by the right-hand side and the fluxes so
    // that they balance exactly.
    std::vector<double> nonOrthogonalPart(m.nFaces(), 0.0);
    const ScalarField previousPressure = state_.pressure;
    for (int nonOrthogonal = 0; nonOrthogonal <= nonOrthogonalCorrectors_; ++nonOrthogonal) {
        updateFluxBoundaryPressure();
        pressureGradient_.compute(state_.pressure.data(), boundaryPressure_.data(), pressureGradientValues_, pressureHessian_);
        parallelFor(m.nFaces(), [&](std::int64_t f) {
            if (m.isInternal(static_cast<mesh::Index>(f)) || pressureBoundaryFaces_[f - nInternal])
                nonOrthogonalPart[f] =
                    pressureGradient_.faceCorrection(static_cast<mesh::Index>(f), pressureGradientValues_, pressureHessian_);
        });
        parallelFor(nCells, [&](std::int64_t c) {
            double sum = -m.cellVolumes[c] * voidageRateAt(static_cast<mesh::Index>(c), dt, weights);
            for (mesh::Index k = m.cellFaceOffsets[c]; k < m.cellFaceOffsets[c + 1]; ++k) {
                const mesh::Index f = m.cellFaces[k];
                if (m.isInternal(f)) {
                    const double sign = m.owner[f] == c ? 1.0 : -1.0;
                    sum += sign * (-predicted[f] + faceDiffusivity[f] * nonOrthogonalPart[f]);
                } else {
                    sum -= predicted[f];
                    const mesh::Index b = f - nInternal;
                    if (pressureBoundaryFaces_[b])
                        sum += faceDiffusivity[f] * (deltas_.orthogonal[f] * boundaryPressure_[b] + nonOrthogonalPart[f]);
                }
            }
            rhs[c] = sum;
        });
        // Only the step's last solve must reach the tolerance: the fluxes of the others are replaced by the next
        // solve's (OpenFOAM's relTol and pFinal). On the Goldschmidt-size bench (tests/bench/bench_coupled_bed.cpp)
        // a step's pressure iterations went from 115 to 64 at the default reduction (GasSettings.hpp).
        SolverControl control = settings_.pressureSolver;
        if (!(finalCorrector && nonOrthogonal == nonOrthogonalCorrectors_)) control.reduction = settings_.pressureReduction;
        const SolveResult result = solveConjugateGradient(pressureEquation_, rhs, state_.pressure, *preconditioner,
                                                          control);
        report.pressureIterations += result.iterations;
        ++report.pressureSolves;
        report.pressureResidual = result.initialResidual;
        report.pressureFinalResidual = result.finalResidual;
        report.converged = report.converged && result.converged;
        if (nonOrthogonal < nonOrthogonalCorrectors_) continue;
        // Conservative fluxes with exactly the gradient the right-hand side used.
        parallelFor(m.nFaces(), [&](std::int64_t f) {
            const mesh::Index owner = m.owner[f];
            if (m.isInternal(static_cast<mesh::Index>(f))) {
                state_.flux[f] = predicted[f] - coefficient[f] * (state_.pressure[m.neighbour[f]] - state_.pressure[owner]) -
                                 faceDiffusivity[f] * nonOrthogonalPart[f];
            } else if (pressureBoundaryFaces_[f - nInternal]) {
                const mesh::Index b = f - nInternal;
                state_.flux[f] = predicted[f] -
                                 faceDiffusivity[f] * (deltas_.orthogonal[f] * (boundaryPressure_[b] - state_.pressure[owner]) +
                                                       nonOrthogonalPart[f]);
            }
        });
    }
    if (settings_.pressureRelaxation < 1.0)
        state_.pressure = previousPressure + settings_.pressureRelaxation * (state_.pressure - previousPressure);
    updateFluxBoundaryPressure();
    pressureGradient_.compute(state_.pressure.data(), boundaryPressure_.data(), pressureGradientValues_, pressureHessian_);
    gaussGradient(m, deltas_, state_.pressure.data(), boundaryPressure_.data(), pressureGradientValues_, pressureForceGradient_);
    if (reconstruction_) {
        // u = HbyA + R(δ): the cell's own momentum balance plus the pressure part of its face velocities
        // (FluxReconstruction.hpp), δ_f = F_f / ε_f − HbyA_f·S_f. On internal faces that is the flux's pressure
        // term, (F_f − F*_f) / ε_f; on boundary faces HbyA_f is the cell's, so a wall or inlet face brings the
        // cell's velocity to the prescribed flux and an outlet face adds its pressure term.
        std::vector<double> faceCorrection(m.nFaces(), 0.0);
        parallelFor(m.nFaces(), [&](std::int64_t f) {
            const double eps = state_.faceVoidage[f];
            if (!(eps > 0.0)) return;
            if (m.isInternal(static_cast<mesh::Index>(f))) faceCorrection[f] = (state_.flux[f] - predicted[f]) / eps;
            else faceCorrection[f] = state_.flux[f] / eps - hByA.row(m.owner[f]).dot(m.faceAreas[f].transpose());
        });
        VectorField correction;
        reconstruction_->reconstruct(faceCorrection, correction);
        parallelFor(nCells, [&](std::int64_t c) { state_.velocity.row(c) = hByA.row(c) + correction.row(c); });
    } else {
        parallelFor(nCells, [&](std::int64_t c) {
            state_.velocity.row(c) = hByA.row(c) - diffusivity[c] * pressureForceGradient_.row(c);
        });
    }
    updateBoundaryConditions();
}

} // namespace cgdem::gas
