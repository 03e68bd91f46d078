#include "engine/coupling/CouplingSetup.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "engine/dem/DemSetup.hpp"

namespace cgdem::coupling {

CouplingSystem& couplingSystemOf(const CaseParams& params, graph::SimulationState& state) {
    if (CouplingSystem* existing = state.find<CouplingSystem>()) return *existing;
    dem::DemSystem& dem = dem::demSystemOf(params, state);
    mesh::PointLocator* locator = state.find<mesh::PointLocator>();
    if (!locator) locator = &state.emplace<mesh::PointLocator>(*state.mesh);
    CouplingSystem& coupling =
        state.emplace<CouplingSystem>(CouplingSettings::fromParams(params), state.mesh, *locator, params.caseDir);
    // The DEM integrates fluid forces only when its columns exist.
    dem.fluid.enable();

    if (const mesh::CellClusters* clusters = coupling.clusters()) {
        graph::FieldSpec spec;
        spec.name = "coupling.cluster_id";
        spec.owner = "coupling";
        spec.location = graph::Location::Cell;
        spec.outputName = "cluster_id";   // the smoothing's cell clusters, fixed for the run
        auto ids = state.fields.declare<std::int64_t>(spec, clusters->clusterOfCell.size(), 0);
        std::copy(clusters->clusterOfCell.begin(), clusters->clusterOfCell.end(), ids.values().begin());
    }
    state.summaryCounts["health.clamped_voidage_cells"] = [&coupling] { return coupling.clampedCellsTotal(); };
    state.summaryCounts["coupling.clamped_cells_last_step"] = [&coupling] { return coupling.clampedCells(); };
    state.summaryCounts["coupling.spread_cells_last_step"] = [&coupling] { return coupling.spreadCells(); };
    state.summaryValues["coupling.max_parcel_to_cell_volume"] = [&coupling, &dem] {
        return coupling.largestParcelToCell(dem.parcels).volumeRatio;
    };
    state.instabilityCauses.push_back([&coupling, &dem] { return coupling.instabilityCause(dem.parcels); });
    state.summaryValues["coupling.min_voidage_unclamped"] = [&coupling] { return coupling.minVoidageSeen(); };
    // A clamped cell's drag and continuity see the floor, not its parcels: any changes the answer there.
    state.warnings.push_back([&coupling, floor = params.coupling.minVoidage]() -> std::string {
        if (coupling.clampedCellsTotal() == 0) return {};
        return fmt::format("coupling.min_voidage = {:g}: the parcels' voidage fell below the floor in {} cell-steps "
                           "(lowest {:.4g}), where drag and continuity see the floor instead of the parcels: parcels "
                           "as large as their cells want coupling.smoothing = \"cell_clusters\" (or \"diffusion\"), "
                           "an overlapping start a settled fill, a soft contact a stiffer particles.youngs_modulus",
                           floor, coupling.clampedCellsTotal(), coupling.minVoidageSeen());
    });
    // |charged to the gas + received by the parcels| over the run, relative to the summed predicted impulses.
    state.summaryValues["coupling.drag_momentum_mismatch"] = [&coupling] {
        const double scale = coupling.momentumScale();
        return scale > 0.0 ? (coupling.momentumChargedToGas() + coupling.momentumReceivedByParcels()).norm() / scale : 0.0;
    };
    // After the DEM section (demSystemOf above registers it first), so a restart restores the parcels first.
    state.checkpointSections.push_back({"coupling", [&coupling](std::ostream& out) { coupling.saveCheckpoint(out); },
                                        [&coupling](std::istream& in) { coupling.loadCheckpoint(in); }});
    state.memory.push_back({"coupling", [&coupling] {
                                const std::size_t cells = coupling.voidage().size(), parcels = coupling.dragForce().size();
                                const GasVelocityReconstruction* reconstruction = coupling.gasVelocityReconstruction();
                                return cells * (3 * sizeof(double) + 2 * sizeof(Vec3)) + parcels * (4 * sizeof(Vec3) + 3 * sizeof(double)) +
                                       (reconstruction ? reconstruction->memoryBytes() + parcels * sizeof(Vec3) : 0);
                            }});
    return coupling;
}

} // namespace cgdem::coupling

namespace cgdem::coupling {
void giveVoidageToGas(const CouplingSystem& coupling, const GasLink& gas, bool firstStep) {
    graph::CellScalars& voidage = gas.voidage->get();
    const auto& eps = coupling.voidage();
    for (std::size_t c = 0; c < eps.size(); ++c) voidage[static_cast<long>(c)] = eps[c];
    const auto& volumeRate = coupling.voidageVolumeRate();
    if (!volumeRate.empty()) {
        const auto& volumes = coupling.mesh().cellVolumes;
        graph::CellScalars& rate = gas.voidageRate->get();
        rate.resize(static_cast<long>(volumeRate.size()));
        for (std::size_t c = 0; c < volumeRate.size(); ++c) rate[static_cast<long>(c)] = volumeRate[c] / volumes[c];
    }
    if (firstStep) {
        gas.voidageOld->get() = voidage;
        gas.voidageOldOld->get() = voidage;
    }
}
} // namespace cgdem::coupling
