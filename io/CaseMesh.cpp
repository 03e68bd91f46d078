#include "io/CaseMesh.hpp"

#include <fmt/format.h>

#include "mesh/GmshReader.hpp"
#include "mesh/InputError.hpp"
#include "mesh/MeshBuilder.hpp"
#include "mesh/Renumbering.hpp"

namespace cgdem::io {

mesh::Mesh loadMeshFile(const std::filesystem::path& file, double size, const std::string& elements, bool renumber) {
    mesh::GmshOptions options;
    options.size = size;
    options.elements = elements;
    const mesh::RawMesh raw = mesh::readGmsh(file, options);
    if (!renumber) return mesh::buildMesh(raw);
    // Reverse Cuthill-McKee needs the cell graph, so address once, permute the element soup, address again.
    const mesh::Mesh first = mesh::buildMesh(raw);
    return mesh::buildMesh(mesh::renumberCells(raw, mesh::reverseCuthillMcKee(first)));
}

mesh::Mesh loadMeshFile(const std::filesystem::path& file, double size, MeshElements elements, bool renumber) {
    return loadMeshFile(file, size, std::string(nameOf(elements)), renumber);
}

std::shared_ptr<const mesh::Mesh> loadCaseMesh(const CaseParams& params) {
    const std::filesystem::path file = params.mesh.file.is_absolute() ? params.mesh.file : params.caseDir / params.mesh.file;
    auto result = std::make_shared<mesh::Mesh>(loadMeshFile(file, params.mesh.size, params.mesh.elements, params.mesh.renumber));
    const std::string config = params.configFile.string();
    for (const BoundaryParams& b : params.boundaries)
        if (result->findPatch(b.name) < 0) {
            std::string names;
            for (const auto& p : result->patches) names += (names.empty() ? "" : ", ") + p.name;
            throw InputError(fmt::format("{}:{}: [boundary.{}] names no physical surface group of {}; its groups are: {}",
                                         config, b.line, b.name, file.filename().string(), names));
        }
    for (const auto& patch : result->patches) {
        bool assigned = false;
        for (const BoundaryParams& b : params.boundaries) assigned |= b.name == patch.name;
        if (!assigned)
            throw InputError(fmt::format("{}: mesh group '{}' of {} ({} faces) has no boundary condition; add a "
                                         "[boundary.{}] table with a type (wall, velocity_inlet, mass_flow_inlet, "
                                         "pressure_outlet, slip_wall)",
                                         config, patch.name, file.filename().string(), patch.size, patch.name));
    }
    return result;
}

} // namespace cgdem::io
