#include "engine/coupling/CouplingSystem.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "engine/coupling/ClusterSmoothing.hpp"
#include "engine/coupling/ParcelDrag.hpp"
#include "engine/coupling/SolidsFluxRate.hpp"
#include "mesh/InputError.hpp"

namespace cgdem::coupling {

CouplingSettings CouplingSettings::fromParams(const CaseParams& params) {
    CouplingSettings s;
    const CouplingParams& c = params.coupling;
    s.drag = c.drag;
    s.dragCorrection = c.dragCorrection;
    s.voidage = c.voidage;
    s.smoothing = c.smoothing;
    if (c.clusterSize > 0.0) s.clusterTarget = mesh::ClusterEdgeLength{c.clusterSize};
    else s.clusterTarget = mesh::ClusterCellCount{static_cast<double>(c.clusterCells)};
    s.bandwidth = c.bandwidth;
    s.gasVelocityAtParcel = c.gasVelocityAtParcel;
    s.sequential = c.scheme == CouplingScheme::Sequential;
    if (s.sequential && s.gasVelocityAtParcel != GasVelocityAtParcel::Cell)
        throw InputError("coupling.scheme = \"sequential\" takes the gas velocity of the parcel's cell; "
                         "set coupling.gas_velocity_at_parcel = \"cell\"");
    s.voidageRate = c.voidageRate;
    if (!(c.minVoidage > 0.0 && c.minVoidage < 1.0)) throw InputError("coupling.min_voidage: expected a value in (0, 1)");
    s.minVoidage = c.minVoidage;
    if (params.gas) {
        s.gasDensity = params.gas->density;
        s.gasViscosity = params.gas->viscosity;
        // Π scaling: μ_CG = l μ (Jurtz Eq. 1), seen by the drag as by the gas solver (GasEffects.cpp).
        if (params.particles && params.coarseGraining.propertyScaling == PropertyScaling::Pi) {
            s.piScaling = true;
            s.gasViscosity *= params.coarseGraining.scaleFactor;
        }
    }
    s.correctionSource = c;
    s.gravity = Vec3(params.gravity[0], params.gravity[1], params.gravity[2]);
    return s;
}

CouplingSystem::CouplingSystem(CouplingSettings settings, std::shared_ptr<const mesh::Mesh> mesh,
                               const mesh::PointLocator& locator, const std::filesystem::path& caseDir)
    : settings_(std::move(settings)), mesh_(std::move(mesh)), locator_(locator) {
    drag_ = makeDragLaw(settings_.drag);
    if (settings_.dragCorrection) {
        CouplingParams p = settings_.correctionSource;
        p.dragCorrection = settings_.dragCorrection;
        emms_ = makeEmmsCorrection(p, caseDir);
    }
    if (settings_.smoothing == Smoothing::CellClusters) clusters_ = mesh::makeCellClusters(*mesh_, settings_.clusterTarget);
    if (settings_.smoothing == Smoothing::Diffusion) diffusion_ = std::make_unique<DiffusionSmoothing>(*mesh_, settings_.bandwidth);
    if (settings_.gasVelocityAtParcel == GasVelocityAtParcel::Gradient) reconstruction_ = std::make_unique<GasVelocityReconstruction>(*mesh_);
    const std::size_t n = static_cast<std::size_t>(mesh_->nCells());
    solids_.assign(n, 0.0);
    voidage_.assign(n, 1.0);
    cellCoefficient_.assign(n, 0.0);
    cellSource_.assign(n, Vec3::Zero());
}

void CouplingSystem::mapVoidage(const dem::ParcelArrays& parcels) {
    ParcelVolumes volumes{&parcels.position, &parcels.radius, &parcels.cell};
    SolidsMapping mapping = mapSolids(*mesh_, locator_, volumes, settings_.voidage, settings_.minVoidage);
    solids_ = std::move(mapping.solids);
    spreadCells_ = mapping.spreadCells;
    if (settings_.voidageRate == VoidageRate::SolidsFlux)
        volumeRate_ = coupling::voidageVolumeRate(*mesh_, cellSolidsFlux(solids_.size(), parcels));
}

CouplingSystem::LargestParcel CouplingSystem::largestParcelToCell(const dem::ParcelArrays& parcels) const {
    LargestParcel largest;
    for (std::size_t i = 0; i < parcels.size(); ++i) {
        if (parcels.cell[i] < 0) continue;
        const double r = parcels.radius[i];
        const double ratio = 4.0 / 3.0 * M_PI * r * r * r / mesh_->cellVolumes[parcels.cell[i]];
        if (ratio > largest.volumeRatio) largest = {ratio, 2.0 * r};
    }
    return largest;
}

std::string CouplingSystem::instabilityCause(const dem::ParcelArrays& parcels) const {
    if (settings_.smoothing != Smoothing::None) return {};
    const LargestParcel largest = largestParcelToCell(parcels);
    if (largest.volumeRatio < kLargeParcelToCellVolume) return {};
    return fmt::format("parcels up to {:.3g} times the volume of the cell holding their centre with coupling.smoothing = "
                       "\"none\": the voidage jumps between cells much smaller than a parcel, which the gas cannot "
                       "resolve; smooth it over a few parcel diameters (coupling.smoothing = \"diffusion\" with "
                       "coupling.bandwidth = {:.3g} m, or \"cell_clusters\") or use cells no smaller than the parcels",
                       largest.volumeRatio, 2.0 * largest.diameter);
}

void CouplingSystem::smooth() {
    if (clusters_) smoothOverClusters(*clusters_, mesh_->cellVolumes, solids_);
    if (diffusion_) diffusion_->smooth(solids_);
    // The same linear, volume-conserving operator on the rate: the gas sees the displacement of the
    // smoothed solids.
    if (!volumeRate_.empty() && clusters_) smoothOverClusters(*clusters_, mesh_->cellVolumes, volumeRate_);
    if (!volumeRate_.empty() && diffusion_) diffusion_->smooth(volumeRate_);
}

void CouplingSystem::finishVoidage() {
    voidage_ = voidageOf(*mesh_, solids_);
    for (double e : voidage_) minVoidageSeen_ = std::min(minVoidageSeen_, e);
    clampedCells_ = clampVoidage(voidage_, settings_.minVoidage);
    clampedTotal_ += clampedCells_;
}

double CouplingSystem::parcelCoefficientAt(double eps, double slip, double d0, double l, double hd) const {
    const double mu = settings_.gasViscosity;
    DragInput in{eps, eps * settings_.gasDensity * d0 * slip / mu, mu, d0};
    const double v0 = M_PI / 6.0 * d0 * d0 * d0;
    return hd * dragWeight(settings_.dragScaling, l) * v0 * drag_->betaPerSolids(in);
}

namespace {
Vec3 rowOf(const gas::VectorField* field, std::int32_t cell) {
    if (!field || cell < 0 || cell >= field->rows()) return Vec3::Zero();
    return field->row(cell).transpose();
}
} // namespace

void CouplingSystem::reconstructGasVelocity(const dem::ParcelArrays& parcels, const GasFields& gas) {
    if (!reconstruction_) return;
    const std::size_t n = parcels.size();
    if (gas.velocity) reconstruction_->update(*gas.velocity);
    else reconstruction_->update(gas::VectorField::Zero(mesh_->nCells(), 3));
    reconstructedGasVelocity_.resize(n);
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
        const std::int32_t c = parcels.cell[i];
        reconstructedGasVelocity_[i] = c >= 0 ? reconstruction_->at(c, parcels.position[i]) : Vec3::Zero();
    });
}

void CouplingSystem::correct(const dem::ParcelArrays& parcels, const GasFields& gas) {
    if (!emms_) return;
    const std::size_t n = parcels.size();
    correction_.resize(n);
    const double rho = settings_.gasDensity, mu = settings_.gasViscosity;
    const bool reconstructed = reconstruction_ && reconstructedGasVelocity_.size() == n;
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
        const std::int32_t c = parcels.cell[i];
        const double eps = c >= 0 ? voidage_[c] : 1.0;
        const Vec3 u = reconstructed && c >= 0 ? reconstructedGasVelocity_[i] : rowOf(gas.velocity, c);
        const double slip = (u - parcels.velocity[i]).norm();
        const double d = settings_.piScaling ? 2.0 * parcels.radius[i] : parcels.primaryDiameter[i];
        correction_[i] = emms_->correction(eps, rho * d * slip / mu);
    });
}

void CouplingSystem::computeDrag(const dem::ParcelArrays& parcels, const std::vector<Vec3>& nonFluidForce,
                                 const GasFields& gas, double dt) {
    const std::size_t n = parcels.size();
    dragForce_.resize(n);
    pressureForce_.resize(n);
    gasSource_.resize(n);
    parcelCoefficient_.resize(n);
    subStepCoefficient_.resize(n);
    parcelGasVelocity_.resize(n);
    const bool corrected = emms_ && correction_.size() == n;
    const bool reconstructed = reconstruction_ && reconstructedGasVelocity_.size() == n;
    const Vec3 hydrostatic = settings_.gasDensity * settings_.gravity;
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
        const std::int32_t c = parcels.cell[i];
        const double r = parcels.radius[i];
        pressureForce_[i] = Vec3::Zero();
        if (settings_.pressureGradientForce && c >= 0) {
            const Vec3 gradP = rowOf(gas.pressureGradientRgh, c) + hydrostatic;
            pressureForce_[i] = -(4.0 / 3.0 * M_PI * r * r * r) * gradP;
        }
        if (c < 0) {   // not in the mesh: no gas to exchange with
            dragForce_[i] = Vec3::Zero(); gasSource_[i] = Vec3::Zero(); parcelCoefficient_[i] = 0.0;
            subStepCoefficient_[i] = 0.0; parcelGasVelocity_[i] = Vec3::Zero();
            return;
        }
        ParcelDragInput in;
        const Vec3 cellVelocity = rowOf(gas.velocity, c);
        in.gasVelocity = reconstructed ? reconstructedGasVelocity_[i] : cellVelocity;
        in.velocity = parcels.velocity[i];
        in.otherForce = (i < nonFluidForce.size() ? nonFluidForce[i] : Vec3::Zero()) + pressureForce_[i];
        in.mass = parcels.mass[i];
        // The drag of W = l³ primaries of d0, or under Π scaling of one particle of the parcel's diameter.
        const double eps = voidage_[c];
        const double d0 = settings_.piScaling ? 2.0 * r : parcels.primaryDiameter[i];
        const double l = settings_.piScaling ? 1.0 : parcels.scaleFactor[i];
        const double hd = corrected ? correction_[i] : 1.0;
        const ParcelDragResult out = parcelDrag(
            in, [&](double slip) { return parcelCoefficientAt(eps, slip, d0, l, hd); }, dt, settings_.implicitDrag);
        dragForce_[i] = out.force;
        gasSource_[i] = out.gasSource;
        // The gas solves for its cell velocity: linearised about u_c (not the parcel's u_p), it gets
        // −K u_c + (K u_c^n − F_drag), exactly −F_drag at u_c = u_c^n (the momentum identity).
        if (reconstructed) gasSource_[i] += out.coefficient * (cellVelocity - in.gasVelocity);
        parcelCoefficient_[i] = out.coefficient;
        if (settings_.sequential && settings_.implicitDrag && in.mass > 0.0) {
            // Partial elimination (Spalding 1980): the parcels, advanced after the gas with its new velocity
            // u^{n+1}, reach v^{n+1} = (v* + a u^{n+1}) / (1 + a) with v* their velocity without drag and
            // a = K Δt / m, so the drag the gas feels is K / (1 + a) (u^{n+1} − v*): the gas's coefficient is
            // K / (1 + a), exactly what the parcels then receive, and its source stays −F_drag at u^n.
            const double reduced = out.coefficient / (1.0 + out.coefficient * dt / in.mass);
            gasSource_[i] -= (out.coefficient - reduced) * cellVelocity;
            parcelCoefficient_[i] = reduced;
        }
        subStepCoefficient_[i] = settings_.implicitDrag ? out.coefficient : 0.0;
        parcelGasVelocity_[i] = in.gasVelocity;
    });
}

void CouplingSystem::exchange(std::size_t nParcels, const std::vector<std::int32_t>& cells,
                              const dem::FluidForces* received, const gas::VectorField* gasVelocity, double dt) {
    const std::size_t nCells = cellCoefficient_.size();
    // Bookkeeping of the gas step that just ended (serial in parcel order: thread-independent): what the
    // gas was charged, Σ V (S − K u^{n+1}) Δt, against what the parcels received, the prediction handed
    // over plus each parcel's impulse beyond it.
    if (received && received->enabled() && dt > 0.0) {
        for (std::size_t i = 0; i < received->unchargedImpulse().size(); ++i)
            if (received->couplingCell()[i] >= 0) receivedByParcels_ += received->unchargedImpulse()[i];
        for (const Vec3& j : received->removedImpulse) receivedByParcels_ += j;
        receivedByParcels_ += predictedImpulse_;
        for (std::size_t c = 0; c < nCells; ++c) {
            const Vec3 u = gasVelocity ? rowOf(gasVelocity, static_cast<std::int32_t>(c)) : Vec3::Zero();
            chargedToGas_ += (mesh_->cellVolumes[c] * dt) * (cellSource_[c] - cellCoefficient_[c] * u);
        }
        momentumScale_ += predictedScale_;
    }
    std::fill(cellCoefficient_.begin(), cellCoefficient_.end(), 0.0);
    std::fill(cellSource_.begin(), cellSource_.end(), Vec3::Zero());
    for (std::size_t i = 0; i < nParcels; ++i) {
        const std::int32_t c = cells[i];
        if (c < 0) continue;
        cellCoefficient_[c] += parcelCoefficient_[i];
        cellSource_[c] += gasSource_[i];
    }
    for (std::size_t c = 0; c < nCells; ++c) {
        const double inverseVolume = 1.0 / mesh_->cellVolumes[c];
        cellCoefficient_[c] *= inverseVolume;
        cellSource_[c] *= inverseVolume;
    }
    // The prediction handed to the DEM with these fields (parcelFluidForces), for the bookkeeping above.
    predictedImpulse_ = Vec3::Zero();
    predictedScale_ = 0.0;
    for (std::size_t i = 0; i < nParcels; ++i) {
        if (cells[i] < 0) continue;
        predictedImpulse_ += dt * dragForce_[i];
        predictedScale_ += dt * dragForce_[i].norm();
    }
}

} // namespace cgdem::coupling
