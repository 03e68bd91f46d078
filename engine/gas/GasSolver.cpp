#include "engine/gas/GasSolver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/gas/DeterministicSum.hpp"

namespace cgdem::gas {

namespace {
std::vector<char> boundaryMask(const mesh::Mesh& mesh, const GasBoundary& boundary, bool pressure) {
    std::vector<char> mask(mesh.nBoundaryFaces(), 0);
    for (mesh::Index b = 0; b < mesh.nBoundaryFaces(); ++b) {
        const bool outlet = boundary.of(mesh, mesh.nInternalFaces + b).kind == BoundaryKind::PressureOutlet;
        mask[b] = pressure ? outlet : !outlet;
    }
    return mask;
}
GradientOrder chooseGradientOrder(const mesh::Mesh& mesh, GradientChoice choice) {
    if (choice == GradientChoice::Linear) return GradientOrder::Linear;
    if (choice == GradientChoice::Quadratic) return GradientOrder::Quadratic;
    for (mesh::CellType type : mesh.cellTypes)
        if (type != mesh::CellType::Hexa) return GradientOrder::Quadratic;
    const double cosLimit = std::cos(5.0 * 3.14159265358979323846 / 180.0);
    for (mesh::Index f = 0; f < mesh.nInternalFaces; ++f) {
        const Vec3 d = mesh.cellCentres[mesh.neighbour[f]] - mesh.cellCentres[mesh.owner[f]];
        if (d.dot(mesh.faceAreas[f]) < cosLimit * d.norm() * mesh.faceAreas[f].norm()) return GradientOrder::Quadratic;
    }
    return GradientOrder::Linear;
}
} // namespace

namespace {
// Cells per aggregate of the two-level pressure preconditioner (4 × 4 × 4 on a structured mesh): measured
// in tests/bench/bench_gas_step.cpp.
constexpr double kCellsPerPressureAggregate = 64.0;
} // namespace

GasSolver::GasSolver(std::shared_ptr<const mesh::Mesh> mesh, GasSettings settings, GasBoundary boundary, graph::FieldStore* store)
    : ownStore_(store ? nullptr : std::make_unique<graph::FieldStore>()), store_(store ? *store : *ownStore_),
      mesh_(std::move(mesh)), settings_(std::move(settings)), boundary_(std::move(boundary)),
      deltas_(FaceDeltas::fromMesh(*mesh_)), pattern_(MatrixPattern::fromMesh(*mesh_)),
      velocityBoundaryFaces_(boundaryMask(*mesh_, boundary_, false)),
      pressureBoundaryFaces_(boundaryMask(*mesh_, boundary_, true)),
      gradientOrder_(chooseGradientOrder(*mesh_, settings_.gradient)),
      velocityGradient_(*mesh_, deltas_, velocityBoundaryFaces_, gradientOrder_),
      pressureGradient_(*mesh_, deltas_, std::vector<char>(mesh_->nBoundaryFaces(), 1), gradientOrder_),
      voidageGradient_(*mesh_, deltas_, std::vector<char>(mesh_->nBoundaryFaces(), 0)),
      boundaryPressure_(mesh_->nBoundaryFaces(), 0.0),
      state_(store_, mesh_->nCells(), mesh_->nFaces(), mesh_->nBoundaryFaces()), momentum_(pattern_),
      pressureEquation_(pattern_), momentumSource_(VectorField::Zero(mesh_->nCells(), 3)),
      pressureCoefficient_(ScalarField::Ones(mesh_->nCells())) {
    const mesh::Mesh& m = *mesh_;
    bool anyNonOrthogonalFace = false;
    for (mesh::Index f = 0; f < m.nFaces() && !anyNonOrthogonalFace; ++f)
        anyNonOrthogonalFace = deltas_.correction[f].norm() > 1e-12 * m.faceAreas[f].norm();
    nonOrthogonalCorrectors_ =
        anyNonOrthogonalFace || gradientOrder_ != GradientOrder::Linear ? settings_.nonOrthogonalCorrectors : 0;
    pressureGradientValues_ = VectorField::Zero(m.nCells(), 3);
    graph::FieldSpec gradient;
    gradient.name = "gas.pressure_gradient";
    gradient.owner = "gas";
    gradient.location = graph::Location::Cell;
    gradient.unit = "Pa/m";   // recomputed every step: not carried
    store_.adoptValue(std::move(gradient), pressureGradientValues_);
    pressureForceGradient_ = VectorField::Zero(m.nCells(), 3);
    // Read by the face corrections before the first pressure gradient when there is no momentum predictor.
    if (gradientOrder_ == GradientOrder::Quadratic) pressureHessian_ = HessianField::Zero(m.nCells(), 6);
    for (mesh::Index b = 0; b < m.nBoundaryFaces(); ++b) {
        const mesh::Index f = m.nInternalFaces + b;
        const PatchCondition& condition = boundary_.of(m, f);
        if (condition.kind == BoundaryKind::PressureOutlet)
            boundaryPressure_[b] = condition.pressure - settings_.density * settings_.gravity.dot(m.faceCentres[f]);
    }
    if (settings_.velocityUpdate == VelocityUpdate::FaceFlux) reconstruction_ = std::make_unique<FluxReconstruction>(m);
    if (settings_.pressurePreconditioner == PressurePreconditioner::Auto)
        settings_.pressurePreconditioner = m.nCells() >= kTwoLevelFromCells ? PressurePreconditioner::TwoLevelAggregation
                                                                          : PressurePreconditioner::BlockIncompleteCholesky;
    if (settings_.pressurePreconditioner == PressurePreconditioner::TwoLevelAggregation)
        pressureAggregates_ = std::make_unique<mesh::CellClusters>(mesh::makeCellClusters(m, mesh::ClusterCellCount{kCellsPerPressureAggregate}));
    updateFaceVoidage();
    updateBoundaryConditions();
    initialisePressure();
    if (settings_.turbulence == TurbulenceModel::RealizableKEpsilon) {
        turbulence_ = std::make_unique<RealizableKEpsilon>(m, pattern_, settings_, boundary_);
        turbulence_->initialise(deltas_, state_);
    }
}

TurbulenceStepReport GasSolver::advanceTurbulence(double dt) {
    if (!turbulence_) throw std::logic_error("GasSolver::advanceTurbulence: the gas is laminar");
    computeVelocityGradients();
    return turbulence_->advance(dt, deltas_, state_, velocityGradients_);
}

void GasSolver::initialisePressure() {
    double sum = 0.0;
    long count = 0;
    for (mesh::Index b = 0; b < mesh_->nBoundaryFaces(); ++b)
        if (pressureBoundaryFaces_[b]) { sum += boundaryPressure_[b]; ++count; }
    state_.pressure.setConstant(count > 0 ? sum / count : 0.0);
    for (mesh::Index b = 0; b < mesh_->nBoundaryFaces(); ++b)
        if (!pressureBoundaryFaces_[b]) boundaryPressure_[b] = state_.pressure[mesh_->owner[mesh_->nInternalFaces + b]];
}

void GasSolver::prescribeVoidage(const std::function<double(const Vec3&)>& voidage) {
    const mesh::Mesh& m = *mesh_;
    parallelFor(m.nCells(), [&](std::int64_t c) { state_.voidage[c] = voidage(m.cellCentres[c]); });
    parallelFor(m.nFaces(), [&](std::int64_t f) { state_.faceVoidage[f] = voidage(m.faceCentres[f]); });
    state_.voidageOld = state_.voidage;
    state_.voidageOldOld = state_.voidage;
    state_.faceVoidageGiven = true;
    updateBoundaryConditions();
}

void GasSolver::setVelocity(const std::function<Vec3(const Vec3&)>& velocity) {
    const mesh::Mesh& m = *mesh_;
    parallelFor(m.nCells(), [&](std::int64_t c) { state_.velocity.row(c) = velocity(m.cellCentres[c]).transpose(); });
    parallelFor(m.nInternalFaces, [&](std::int64_t f) {
        state_.flux[f] = state_.faceVoidage[f] * velocity(m.faceCentres[f]).dot(m.faceAreas[f]);
    });
    updateBoundaryConditions();
    for (mesh::Index b = 0; b < m.nBoundaryFaces(); ++b) {
        const mesh::Index f = m.nInternalFaces + b;
        if (boundary_.of(m, f).kind == BoundaryKind::PressureOutlet)
            state_.flux[f] = state_.faceVoidage[f] * velocity(m.faceCentres[f]).dot(m.faceAreas[f]);
    }
    state_.velocityOld = state_.velocity;
    state_.velocityOldOld = state_.velocity;
    state_.fluxOld = state_.flux;
    state_.fluxOldOld = state_.flux;
}

void GasSolver::updateFaceVoidage() {
    if (state_.faceVoidageGiven) return;
    const mesh::Mesh& m = *mesh_;
    VectorField gradient;
    HessianField unused;
    voidageGradient_.compute(state_.voidage.data(), nullptr, gradient, unused);
    parallelFor(m.nFaces(), [&](std::int64_t f) {
        const mesh::Index owner = m.owner[f];
        if (m.isInternal(static_cast<mesh::Index>(f))) {
            const double w = m.faceWeights[f];
            state_.faceVoidage[f] = w * state_.voidage[owner] + (1.0 - w) * state_.voidage[m.neighbour[f]];
        } else {
            // Second-order extrapolation to the boundary, kept inside (0, 1] for a noisy coupled field.
            const double extrapolated = state_.voidage[owner] + gradient.row(owner).dot(deltas_.delta[f]);
            state_.faceVoidage[f] = std::clamp(extrapolated, 0.5 * state_.voidage[owner], 1.0);
        }
    });
}

void GasSolver::updateBoundaryConditions() {
    const mesh::Mesh& m = *mesh_;
    parallelFor(m.nBoundaryFaces(), [&](std::int64_t b) {
        const mesh::Index f = m.nInternalFaces + static_cast<mesh::Index>(b);
        const PatchCondition& condition = boundary_.of(m, f);
        const Vec3& area = m.faceAreas[f];
        const Vec3 normal = area.normalized();
        const double eps = state_.faceVoidage[f];
        const Vec3 cell = state_.velocity.row(m.owner[f]).transpose();
        Vec3 value = Vec3::Zero();
        switch (condition.kind) {
        case BoundaryKind::VelocityInlet:
        case BoundaryKind::MassFlowInlet:
            if (condition.velocityProfile) {
                value = condition.velocityProfile(m.faceCentres[f]);
                state_.flux[f] = eps * value.dot(area);
            } else if (condition.normalInflow) {
                value = -condition.normalSuperficialSpeed / eps * normal;
                state_.flux[f] = -condition.normalSuperficialSpeed * area.norm();
            } else {
                value = condition.superficialVelocity / eps;
                state_.flux[f] = condition.superficialVelocity.dot(area);
            }
            break;
        case BoundaryKind::Wall:
            state_.flux[f] = 0.0;
            break;
        case BoundaryKind::SlipWall:
            value = cell - cell.dot(normal) * normal;
            state_.flux[f] = 0.0;
            break;
        case BoundaryKind::PressureOutlet: {
            value = state_.flux[f] >= 0.0 ? cell : Vec3(cell.dot(normal) * normal);
            // Backflow comes from the ambient at rest: its total pressure, not its static pressure, is the
            // outlet's (OpenFOAM's totalPressure), p_b = p_0 − ½ ρ u_n². With the static pressure held instead,
            // gas entering an outlet face gains ½ ρ u_n² that nothing supplied, and one face's inflow grew
            // without bound under a bed that filled the column (cases/psri_semicircular/README.md).
            const double inflowSpeed = state_.flux[f] < 0.0 && eps > 0.0 ? state_.flux[f] / (eps * area.norm()) : 0.0;
            boundaryPressure_[b] = condition.pressure - settings_.density * settings_.gravity.dot(m.faceCentres[f]) -
                                   0.5 * settings_.density * inflowSpeed * inflowSpeed;
            break;
        }
        }
        state_.boundaryVelocity.row(b) = value.transpose();
    });
}

GasSolver::TimeWeights GasSolver::timeWeights() const {
    if (settings_.timeScheme == TimeScheme::Bdf2 && state_.steps >= 1) return {1.5, 2.0, 0.5};
    return {1.0, 1.0, 0.0};
}

GasStepReport GasSolver::advance(double dt) {
    GasStepReport report;
    state_.velocityOldOld = state_.velocityOld;
    state_.velocityOld = state_.velocity;
    state_.fluxOldOld = state_.fluxOld;
    state_.fluxOld = state_.flux;
    const TimeWeights weights = timeWeights();
    updateFaceVoidage();
    if (settings_.model == MomentumModel::A) pressureCoefficient_ = state_.voidage;
    else pressureCoefficient_.setOnes();
    updateBoundaryConditions();
    for (int outer = 0; outer < settings_.outerCorrectors; ++outer) {
        assembleMomentum(dt, weights, report);
        if (outer == 0) computeOldVelocityGradients(weights);
        if (settings_.momentumPredictor) solveMomentum(report);
        for (int corrector = 0; corrector < settings_.correctors; ++corrector)
            correctPressure(dt, weights, outer + 1 == settings_.outerCorrectors && corrector + 1 == settings_.correctors, report);
    }
    imbalance_ = computeImbalance(dt, weights);
    const ScalarField& imbalance = imbalance_;
    const mesh::Mesh& m = *mesh_;
    // The scale is the volume flow the step moves: through the boundary plus what the voidage change
    // displaces (V |d(eps)/dt|), with a floor of 1e-5 of the domain volume per step. A closed box with
    // parcels falling has no net boundary flux and, in the many steps where no parcel changes cell, no
    // displacement either: the gas is then at rest and its fluxes are the pressure solver's residual
    // (relative to |b|, which holds the body forces the pressure balances). Normalising by the boundary
    // flux alone turned the round-off sum of those residuals into a relative error of 1; the floor keeps
    // the measure relative to the flow in flow-through beds (U dt / H ~ 1e-4..1e-3 of the domain per step).
    const double boundaryFlow =
        deterministicSum(m.nBoundaryFaces(), [&](std::int64_t b) { return std::abs(state_.flux[m.nInternalFaces + b]); });
    const double displacedFlow = deterministicSum(m.nCells(), [&](std::int64_t c) {
        return m.cellVolumes[c] * std::abs(voidageRateAt(static_cast<mesh::Index>(c), dt, weights));
    });
    const double domainFlow = deterministicSum(m.nCells(), [&](std::int64_t c) { return m.cellVolumes[c]; }) / dt;
    const double scale = boundaryFlow + displacedFlow + 1e-5 * domainFlow;
    report.continuityGlobal = std::abs(deterministicSum(m.nCells(), [&](std::int64_t c) { return imbalance[c]; })) / scale;
    report.continuityLocal = deterministicSum(m.nCells(), [&](std::int64_t c) { return std::abs(imbalance[c]); }) / scale;
    state_.voidageOldOld = state_.voidageOld;
    state_.voidageOld = state_.voidage;
    ++state_.steps;
    return report;
}

double GasSolver::voidageRateAt(mesh::Index c, double dt, const TimeWeights& w) const {
    if (state_.voidageRate.size() > 0) return state_.voidageRate[c];
    return (w.current * state_.voidage[c] - w.old * state_.voidageOld[c] + w.oldOld * state_.voidageOldOld[c]) / dt;
}

ScalarField GasSolver::computeImbalance(double dt, const TimeWeights& w) const {
    const mesh::Mesh& m = *mesh_;
    ScalarField imbalance(m.nCells());
    parallelFor(m.nCells(), [&](std::int64_t c) {
        double sum = m.cellVolumes[c] * voidageRateAt(static_cast<mesh::Index>(c), dt, w);
        for (mesh::Index k = m.cellFaceOffsets[c]; k < m.cellFaceOffsets[c + 1]; ++k) {
            const mesh::Index f = m.cellFaces[k];
            sum += m.owner[f] == c ? state_.flux[f] : -state_.flux[f];
        }
        imbalance[c] = sum;
    });
    return imbalance;
}

ScalarField GasSolver::staticPressure() const {
    const mesh::Mesh& m = *mesh_;
    ScalarField p(m.nCells());
    parallelFor(m.nCells(), [&](std::int64_t c) {
        p[c] = state_.pressure[c] + settings_.density * settings_.gravity.dot(m.cellCentres[c]);
    });
    return p;
}

std::size_t GasSolver::memoryBytes() const {
    const std::size_t cells = static_cast<std::size_t>(mesh_->nCells());
    std::size_t oldGradients = 0;
    for (int i = 0; i < 3; ++i)
        oldGradients += sizeof(double) * static_cast<std::size_t>(oldVelocityGradients_[i].size() + oldOldVelocityGradients_[i].size());
    return oldGradients + deltas_.memoryBytes() + pattern_->memoryBytes() + velocityGradient_.memoryBytes() +
           pressureGradient_.memoryBytes() + voidageGradient_.memoryBytes() + momentum_.memoryBytes() +
           pressureEquation_.memoryBytes() + (turbulence_ ? turbulence_->memoryBytes() : 0) + sizeof(double) * (cells * (1 + 9 + 3 + 3 + (gradientOrder_ == GradientOrder::Quadratic ? 24 : 0)) + boundaryPressure_.size());
}

} // namespace cgdem::gas
