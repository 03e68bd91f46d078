#include "engine/coupling/EnergyBudget.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace cgdem::coupling {

double boundaryPower(const mesh::Mesh& mesh, const gas::ScalarField& pressureRgh, const gas::VectorField& velocity,
                     const std::vector<double>& flux, double gasDensity) {
    double power = 0.0;
    const auto first = static_cast<mesh::Index>(mesh.neighbour.size());
    for (mesh::Index f = first; f < mesh.nFaces(); ++f) {
        if (flux[f] == 0.0) continue;   // walls
        const mesh::Index c = mesh.owner[f];
        const double head = pressureRgh[c] + 0.5 * gasDensity * velocity.row(c).squaredNorm();
        power -= head * flux[f];
    }
    return power;
}

double parcelMechanicalEnergy(const dem::ParcelArrays& parcels, const mesh::Vec3& gravity, const mesh::Vec3& datum) {
    double energy = 0.0;
    for (std::size_t i = 0; i < parcels.size(); ++i) {
        energy += parcels.mass[i] * (0.5 * parcels.velocity[i].squaredNorm() - gravity.dot(parcels.position[i] - datum));
        if (parcels.rotation) energy += 0.5 * parcels.inertia[i] * parcels.angularVelocity[i].squaredNorm();
    }
    return energy;
}

std::string EnergyBudget::account(double parcelEnergy, double boundaryPower, double dt) {
    if (!started_) {
        started_ = true;
        initial_ = parcelEnergy;
        return {};
    }
    supplied_ += boundaryPower * dt;
    gain_ = parcelEnergy - initial_;
    const double allowance = 2.0 * std::max(supplied_, 0.0) + margin_;
    worstShare_ = std::max(worstShare_, gain_ / allowance);
    if (gain_ <= allowance) return {};
    return fmt::format("the parcels' kinetic + potential energy rose by {:.4g} J since the start, more than twice the "
                       "{:.4g} J the gas brought in through the boundary plus a {:.3g} J margin (check: energy budget; "
                       "the drag exchange makes energy — smooth the voidage, coupling.smoothing = \"cell_clusters\" or "
                       "\"diffusion\", or refine the parcels against the cells)",
                       gain_, supplied_, margin_);
}

} // namespace cgdem::coupling
