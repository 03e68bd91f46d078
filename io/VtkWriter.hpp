#pragma once
// VTK XML output for ParaView: gas cells as .vtu (vtkXMLUnstructuredGridWriter) and parcels as .vtp
// (vtkXMLPolyDataWriter), zlib-compressed binary data, by default inline (see VtkEncoding in
// engine/graph/CaseParams.hpp). VTK stays an implementation detail: callers hand over non-owning views of
// their arrays, so engine code never includes a VTK header.
// Both files are written atomically (io/AtomicFile.hpp) and failures throw OutputError.
#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "engine/graph/CaseParams.hpp"
#include "engine/graph/SimulationState.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::io {

// A named array with one value (components = 1) or one 3-vector (components = 3) per cell or per point,
// stored entity by entity (x0 y0 z0 x1 y1 z1 ...). Real fields are written as Float64, cluster or
// partition ids as Int32 and parcel ids as Int64, so the file holds exactly what the solver holds.
struct FieldView {
    std::string name;
    int components = 1;
    std::variant<const double*, const std::int32_t*, const std::int64_t*> values;
};
using CellField = FieldView;    // nCells * components values
using PointField = FieldView;   // nPositions * components values

// Writes the mesh points and cells (VTK_TETRA, VTK_HEXAHEDRON, VTK_WEDGE, VTK_PYRAMID; gmsh's prism node
// order is converted to VTK's wedge order) with the given cell data.
void writeCellsVtu(const std::filesystem::path& path, const mesh::Mesh& mesh, const std::vector<CellField>& fields,
                   VtkEncoding encoding = VtkEncoding::Inline);

// Writes parcels as one vertex cell each at `positions`, with the given point data.
void writeParcelsVtp(const std::filesystem::path& path, const std::vector<mesh::Vec3>& positions,
                     const std::vector<PointField>& fields, VtkEncoding encoding = VtkEncoding::Inline);

// A state's published cell fields on its mesh, and its parcels with their published fields: what a
// snapshot of a run holds (io/CaseRun.cpp) and what the output benchmark writes.
void writeStateCellsVtu(const std::filesystem::path& path, const graph::SimulationState& state, VtkEncoding encoding);
void writeStateParcelsVtp(const std::filesystem::path& path, const graph::SimulationState& state, VtkEncoding encoding);

} // namespace cgdem::io
