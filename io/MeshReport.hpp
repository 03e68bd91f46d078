#pragma once
// `cgdem mesh`: statistics and quality of a case's mesh (or of a bare .msh/.geo), as text or JSON, and
// mesh.vtu with the per-cell quality measures and the cell-cluster ids for ParaView.
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace cgdem::io {

struct MeshReportOptions {
    double size = 0.0;          // .geo target size [m]; 0 = from the case or the .geo
    bool json = false;
    std::filesystem::path outDir;
    std::vector<std::string> overrides;
};

void reportMesh(const std::filesystem::path& caseOrMesh, const MeshReportOptions& options, std::ostream& out);

} // namespace cgdem::io
