// Once per coupling step, after the DEM branch: locate every parcel in the mesh (hinted by its previous
// cell) and take out those that left it — counted as exited when they crossed an outlet face, lost when
// they crossed anything else. inserted − exited − lost = parcels present, always.
// The located cells ("dem.cells") are what the coupling reads next.
#include <limits>

#include "engine/dem/DemSetup.hpp"
#include "engine/graph/Effect.hpp"
#include "engine/graph/SimulationState.hpp"
#include "mesh/PointLocator.hpp"

namespace cgdem::dem {

namespace {

// The patch a point outside the mesh crossed: the boundary face of its last cell it lies beyond the most,
// or, when the parcel moved more than a cell since (its last cell has no such face), the nearest boundary
// face it lies beyond.
int crossedPatch(const mesh::Mesh& mesh, const Vec3& x, mesh::Index lastCell) {
    auto beyond = [&](mesh::Index f) { return (x - mesh.faceCentres[f]).dot(mesh.faceAreas[f].normalized()); };
    mesh::Index best = -1;
    double bestDistance = 0.0;
    if (lastCell >= 0)
        for (mesh::Index k = mesh.cellFaceOffsets[lastCell]; k < mesh.cellFaceOffsets[lastCell + 1]; ++k) {
            const mesh::Index f = mesh.cellFaces[k];
            if (mesh.isInternal(f)) continue;
            const double d = beyond(f);
            if (d > bestDistance) { bestDistance = d; best = f; }
        }
    if (best < 0) {
        double nearest = std::numeric_limits<double>::max();
        for (mesh::Index f = mesh.nInternalFaces; f < mesh.nFaces(); ++f) {
            if (beyond(f) < 0.0) continue;
            const double d = (x - mesh.faceCentres[f]).squaredNorm();
            if (d < nearest) { nearest = d; best = f; }
        }
    }
    return best < 0 ? -1 : mesh.patchOf(best);
}

std::vector<graph::Task> makeExitTasks(const CaseParams& params, graph::SimulationState& state) {
    DemSystem& dem = demSystemOf(params, state);
    if (!state.mesh) return {};   // parcels without a mesh (unit tests): nothing to leave
    const mesh::Mesh& mesh = *state.mesh;
    mesh::PointLocator* locator = state.find<mesh::PointLocator>();
    if (!locator) locator = &state.emplace<mesh::PointLocator>(mesh);
    std::vector<char> outletPatch(mesh.patches.size(), 0);
    for (const BoundaryParams& b : params.boundaries)
        if (b.type == BoundaryType::PressureOutlet && mesh.findPatch(b.name) >= 0) outletPatch[mesh.findPatch(b.name)] = 1;

    graph::Task locate;
    locate.name = "dem.locate";
    locate.reads = {"dem.velocity"};
    locate.writes = {"dem.cells"};
    locate.body = [&dem, locator, &mesh, outletPatch](const graph::StepContext&) {
        std::vector<mesh::Vec3> positions(dem.parcels.position.begin(), dem.parcels.position.end());
        std::vector<mesh::Index> cells(dem.parcels.cell.begin(), dem.parcels.cell.end());
        locator->locateAll(positions, cells);
        std::vector<char> exited(cells.size(), 0), lost(cells.size(), 0);
        bool anyExited = false, anyLost = false;
        for (std::size_t i = 0; i < cells.size(); ++i) {
            if (cells[i] >= 0) { dem.parcels.cell[i] = cells[i]; continue; }
            const int patch = crossedPatch(mesh, positions[i], dem.parcels.cell[i]);
            if (patch >= 0 && outletPatch[patch]) { exited[i] = 1; anyExited = true; }
            else { lost[i] = 1; anyLost = true; }
        }
        // Lost parcels first, then exited ones from what remains (masks shrink with the arrays).
        if (anyLost) {
            dem.remove(lost, false);
            if (anyExited) {
                std::vector<char> remaining;
                for (std::size_t i = 0; i < lost.size(); ++i) if (!lost[i]) remaining.push_back(exited[i]);
                exited.swap(remaining);
            }
        }
        if (anyExited) dem.remove(exited, true);
    };
    return {locate};
}

} // namespace

CGDEM_REGISTER_EFFECT(graph::Effect{
    "dem.exits", graph::Phase::Couple,
    "locate parcels in the mesh; count parcels leaving through outlets as exited, elsewhere as lost",
    [](const CaseParams& p) { return p.particles.has_value(); }, makeExitTasks});

} // namespace cgdem::dem
