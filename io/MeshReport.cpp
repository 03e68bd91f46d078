#include "io/MeshReport.hpp"

#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/AtomicFile.hpp"
#include "io/CaseMesh.hpp"
#include "io/Config.hpp"
#include "io/VtkWriter.hpp"
#include "mesh/CellClusters.hpp"
#include "mesh/MeshQuality.hpp"
#include "mesh/Renumbering.hpp"

namespace cgdem::io {

void reportMesh(const std::filesystem::path& caseOrMesh, const MeshReportOptions& options, std::ostream& out) {
    const std::string ext = caseOrMesh.extension().string();
    std::string name;
    mesh::Mesh mesh;
    // Clusters shown in mesh.vtu: the case's cell-cluster target when it has one, else 8 cells (Jurtz et al.
    // 2020 used 8-cell clusters).
    mesh::ClusterTarget clusterTarget = mesh::ClusterCellCount{8};
    if (ext == ".msh" || ext == ".geo") {
        name = caseOrMesh.stem().string();
        mesh = loadMeshFile(caseOrMesh, options.size, MeshElements::Auto, false);
    } else {
        CaseParams params = loadConfig(caseOrMesh, options.overrides);
        if (options.size > 0.0) params.mesh.size = options.size;
        name = params.name;
        const auto file = params.mesh.file.is_absolute() ? params.mesh.file : params.caseDir / params.mesh.file;
        mesh = loadMeshFile(file, params.mesh.size, params.mesh.elements, params.mesh.renumber);
        if (params.coupling.clusterSize > 0.0) clusterTarget = mesh::ClusterEdgeLength{params.coupling.clusterSize};
        else clusterTarget = mesh::ClusterCellCount{static_cast<double>(params.coupling.clusterCells)};
    }
    const mesh::CellClusters clusters = mesh::makeCellClusters(mesh, clusterTarget);
    const mesh::MeshQuality quality = mesh::computeQuality(mesh);

    std::map<std::string, long> byType;
    for (auto t : mesh.cellTypes) ++byType[mesh::cellTypeName(t)];
    mesh::Vec3 lo = mesh.points.front(), hi = mesh.points.front();
    for (const auto& p : mesh.points) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }

    nlohmann::json j;
    j["mesh"] = mesh.source;
    j["cells"] = mesh.nCells();
    for (const auto& [type, count] : byType) j["cells_by_type"][type] = count;
    j["faces"] = mesh.nFaces();
    j["internal_faces"] = mesh.nInternalFaces;
    j["points"] = mesh.nPoints();
    j["volume_m3"] = mesh.totalVolume();
    j["bounds_m"] = {{lo.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), hi.z()}};
    for (std::size_t p = 0; p < mesh.patches.size(); ++p)
        j["patches"].push_back({{"name", mesh.patches[p].name}, {"faces", mesh.patches[p].size},
                                {"area_m2", mesh.patchArea(static_cast<int>(p))}});
    j["quality"] = {{"max_non_orthogonality_deg", quality.maxNonOrthogonality},
                    {"mean_non_orthogonality_deg", quality.meanNonOrthogonality},
                    {"max_skewness", quality.maxSkewness},
                    {"max_aspect_ratio", quality.maxAspectRatio},
                    {"min_volume_m3", quality.minVolume},
                    {"max_volume_m3", quality.maxVolume}};
    j["memory_bytes"] = mesh.memoryBytes();
    j["cell_bandwidth"] = mesh::cellBandwidth(mesh);
    j["clusters"] = {{"count", clusters.clusterCount},
                     {"mean_cells", double(mesh.nCells()) / clusters.clusterCount},
                     {"target_cells", mesh::cellsPerCluster(mesh, clusterTarget)}};

    const std::filesystem::path outDir = options.outDir.empty() ? std::filesystem::path("out") / name : options.outDir;
    createOutputFolder(outDir);
    // A mesh of another size than the case's is named for its size, so it never replaces the mesh.vtu of
    // the case's own mesh in the same folder.
    const std::string vtuName = options.size > 0.0 ? fmt::format("mesh_size_{:g}.vtu", options.size) : "mesh.vtu";
    writeCellsVtu(outDir / vtuName, mesh,
                  {{"volume", 1, mesh.cellVolumes.data()},
                   {"non_orthogonality", 1, quality.cellNonOrthogonality.data()},
                   {"aspect_ratio", 1, quality.cellAspectRatio.data()},
                   {"cluster_id", 1, clusters.clusterOfCell.data()}});
    j["vtu"] = (outDir / vtuName).string();

    if (options.json) {
        out << j.dump(2) << "\n";
        return;
    }
    out << fmt::format("mesh {}\n  cells {}:", mesh.source, mesh.nCells());
    for (const auto& [type, count] : byType) out << fmt::format(" {} {}", count, type);
    out << fmt::format("\n  faces {} ({} internal, {} boundary), points {}\n", mesh.nFaces(), mesh.nInternalFaces,
                       mesh.nBoundaryFaces(), mesh.nPoints());
    out << fmt::format("  volume {:.8g} m3, bounds ({:.6g}, {:.6g}, {:.6g}) - ({:.6g}, {:.6g}, {:.6g}) m\n", mesh.totalVolume(),
                       lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
    for (std::size_t p = 0; p < mesh.patches.size(); ++p)
        out << fmt::format("  patch {:<14} {:>8} faces {:>12.6g} m2\n", mesh.patches[p].name, mesh.patches[p].size,
                           mesh.patchArea(static_cast<int>(p)));
    out << fmt::format("  non-orthogonality max {:.2f} deg, mean {:.2f} deg; skewness max {:.3f}; aspect ratio max {:.2f}\n",
                       quality.maxNonOrthogonality, quality.meanNonOrthogonality, quality.maxSkewness, quality.maxAspectRatio);
    out << fmt::format("  cell volume min {:.4g} max {:.4g} m3; memory {:.1f} MB ({:.0f} B per cell)\n", quality.minVolume,
                       quality.maxVolume, mesh.memoryBytes() / 1e6, double(mesh.memoryBytes()) / mesh.nCells());
    out << fmt::format("  cell bandwidth {} (largest |owner - neighbour|; [mesh] renumber = true reorders by RCM)\n",
                       mesh::cellBandwidth(mesh));
    out << fmt::format("  cell clusters {} (mean {:.2f} cells, target {:.2f})\n", clusters.clusterCount,
                       double(mesh.nCells()) / clusters.clusterCount, mesh::cellsPerCluster(mesh, clusterTarget));
    out << "  wrote " << (outDir / vtuName).string() << "\n";
}

} // namespace cgdem::io
