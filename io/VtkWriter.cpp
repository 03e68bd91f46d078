#include "io/VtkWriter.hpp"

#include <algorithm>
#include <array>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkExecutive.h>
#include <vtkIdTypeArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "io/AtomicFile.hpp"
#include "io/VtkErrorCapture.hpp"

namespace cgdem::io {

namespace {

using mesh::CellType;
using mesh::Index;

int vtkCellTypeOf(CellType type) {
    switch (type) {
    case CellType::Tetra: return VTK_TETRA;
    case CellType::Hexa: return VTK_HEXAHEDRON;
    case CellType::Prism: return VTK_WEDGE;
    case CellType::Pyramid: return VTK_PYRAMID;
    }
    throw std::invalid_argument("writeCellsVtu: unknown cell type");
}

// Position in the gmsh node list of VTK's node k. Tetra, hexahedron and pyramid agree (gmsh manual
// "Node ordering"; VTK file formats, Figure 2). The prism does not: gmsh's bottom triangle 0-1-2 turns
// counter-clockwise seen from the top triangle, VTK's wedge wants it clockwise (its right-hand normal points
// away from 3-4-5, vtkWedge.h), so each triangle is traversed in reverse. tests/unit/test_vtk_output.cpp
// proves it: VTK computes positive volumes equal to the analytic ones.
constexpr std::array<int, 6> kWedgeFromGmshPrism{0, 2, 1, 3, 5, 4};

void addPoints(vtkPointSet& dataSet, const std::vector<mesh::Vec3>& positions) {
    auto coordinates = vtkSmartPointer<vtkDoubleArray>::New();
    coordinates->SetNumberOfComponents(3);
    coordinates->SetNumberOfTuples(static_cast<vtkIdType>(positions.size()));
    double* out = coordinates->GetPointer(0);
    for (const mesh::Vec3& position : positions) {
        *out++ = position.x();
        *out++ = position.y();
        *out++ = position.z();
    }
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetData(coordinates);
    dataSet.SetPoints(points);
}

template <class VtkArray, class Value>
vtkSmartPointer<vtkDataArray> copyToVtk(const FieldView& field, const Value* values, vtkIdType count) {
    auto array = vtkSmartPointer<VtkArray>::New();
    array->SetName(field.name.c_str());
    array->SetNumberOfComponents(field.components);
    array->SetNumberOfTuples(count);
    const vtkIdType nValues = count * field.components;
    std::copy(values, values + nValues, array->GetPointer(0));
    return array;
}

// Copies each field into VTK's attribute data; sizes are known only to the caller, so the caller's
// contract (count * components values) is the one thing we cannot check.
void addFields(vtkDataSetAttributes& attributes, const std::vector<FieldView>& fields, vtkIdType count,
               const char* writerName) {
    std::set<std::string> names;
    for (const FieldView& field : fields) {
        if (field.name.empty()) throw std::invalid_argument(fmt::format("{}: a field has no name", writerName));
        if (!names.insert(field.name).second)
            throw std::invalid_argument(fmt::format("{}: field '{}' given twice", writerName, field.name));
        if (field.components != 1 && field.components != 3)
            throw std::invalid_argument(fmt::format("{}: field '{}' has {} components; expected 1 or 3", writerName,
                                                    field.name, field.components));
        const bool isNull = std::visit([](auto pointer) { return pointer == nullptr; }, field.values);
        if (isNull && count > 0)
            throw std::invalid_argument(fmt::format("{}: field '{}' has no values", writerName, field.name));
        vtkSmartPointer<vtkDataArray> array;
        if (const auto* reals = std::get_if<const double*>(&field.values))
            array = copyToVtk<vtkDoubleArray>(field, *reals, count);
        else if (const auto* ints = std::get_if<const std::int32_t*>(&field.values))
            array = copyToVtk<vtkTypeInt32Array>(field, *ints, count);
        else
            array = copyToVtk<vtkTypeInt64Array>(field, std::get<const std::int64_t*>(field.values), count);
        attributes.AddArray(array);
    }
}

// VTK renders the file into memory and writeFileAtomically puts it on disk: a full disk or a file-size limit
// is then reported like every other output's (the file and the system's reason), and never reaches VTK
// 9.1's own error path for inline data, which frees position arrays it never allocated (a crash, seen with
// RLIMIT_FSIZE). The cost is one copy of the file in memory while it is written.
template <class Writer>
void writeAtomicallyWithVtk(const std::filesystem::path& path, vtkDataObject& data, VtkEncoding encoding) {
    auto writer = vtkSmartPointer<Writer>::New();
    const auto errors = VtkErrorCapture::attachTo(writer);
    writer->SetInputData(&data);
    writer->WriteToOutputStringOn();
    if (encoding == VtkEncoding::Appended) {
        writer->SetDataModeToAppended();
        writer->EncodeAppendedDataOff();   // raw binary, not base64
    } else {
        writer->SetDataModeToBinary();     // base64 of the compressed blocks inside each DataArray
    }
    writer->SetCompressorTypeToZLib();
    writer->SetHeaderTypeToUInt64();   // block sizes beyond 4 GiB for large parcel counts
    // The pipeline reports a generic "returned failure for request" on the executive; the writer's own
    // message and error code say what went wrong, so the executive's is captured only to keep it quiet.
    const auto pipelineErrors = VtkErrorCapture::attachTo(writer->GetExecutive());
    if (writer->Write() != 1 || writer->GetErrorCode() != vtkErrorCode::NoError) {
        std::string message = fmt::format("{}: VTK could not write the file", path.string());
        if (errors->hasError()) message += ": " + errors->message();
        if (const unsigned long code = writer->GetErrorCode(); code != vtkErrorCode::NoError)
            message += fmt::format(": {}", vtkErrorCode::GetStringFromErrorCode(code));
        throw OutputError(message);
    }
    writeFileAtomically(path, writer->GetOutputString());
}

} // namespace

void writeCellsVtu(const std::filesystem::path& path, const mesh::Mesh& mesh, const std::vector<CellField>& fields,
                   VtkEncoding encoding) {
    const Index nCells = mesh.nCells();
    if (mesh.cellPointOffsets.size() != static_cast<std::size_t>(nCells) + 1 ||
        mesh.cellPoints.size() != static_cast<std::size_t>(mesh.cellPointOffsets.back()))
        throw std::invalid_argument(fmt::format("writeCellsVtu {}: cell point lists do not match the cell count",
                                                path.string()));

    auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
    addPoints(*grid, mesh.points);

    auto types = vtkSmartPointer<vtkUnsignedCharArray>::New();
    types->SetNumberOfValues(nCells);
    auto offsets = vtkSmartPointer<vtkIdTypeArray>::New();
    offsets->SetNumberOfValues(nCells + 1);
    auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
    connectivity->SetNumberOfValues(static_cast<vtkIdType>(mesh.cellPoints.size()));
    offsets->SetValue(0, 0);
    for (Index cell = 0; cell < nCells; ++cell) {
        const CellType type = mesh.cellTypes[cell];
        const Index first = mesh.cellPointOffsets[cell];
        const Index count = mesh.cellPointOffsets[cell + 1] - first;
        if (count != mesh::nodesPerCell(type))
            throw std::invalid_argument(fmt::format("writeCellsVtu {}: cell {} ({}) has {} points", path.string(),
                                                    cell, mesh::cellTypeName(type), count));
        types->SetValue(cell, static_cast<unsigned char>(vtkCellTypeOf(type)));
        for (Index k = 0; k < count; ++k) {
            const Index gmshNode = type == CellType::Prism ? kWedgeFromGmshPrism[k] : k;
            const Index point = mesh.cellPoints[first + gmshNode];
            if (point < 0 || point >= mesh.nPoints())
                throw std::invalid_argument(
                    fmt::format("writeCellsVtu {}: cell {} refers to point {} of {}", path.string(), cell, point,
                                mesh.nPoints()));
            connectivity->SetValue(first + k, point);
        }
        offsets->SetValue(cell + 1, first + count);
    }
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    cells->SetData(offsets, connectivity);
    grid->SetCells(types, cells);

    addFields(*grid->GetCellData(), fields, nCells, "writeCellsVtu");
    writeAtomicallyWithVtk<vtkXMLUnstructuredGridWriter>(path, *grid, encoding);
}

void writeParcelsVtp(const std::filesystem::path& path, const std::vector<mesh::Vec3>& positions,
                     const std::vector<PointField>& fields, VtkEncoding encoding) {
    const auto nParcels = static_cast<vtkIdType>(positions.size());
    auto parcels = vtkSmartPointer<vtkPolyData>::New();
    addPoints(*parcels, positions);

    // One vertex cell per parcel: ParaView then renders and selects parcels individually.
    auto offsets = vtkSmartPointer<vtkIdTypeArray>::New();
    offsets->SetNumberOfValues(nParcels + 1);
    auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
    connectivity->SetNumberOfValues(nParcels);
    for (vtkIdType parcel = 0; parcel < nParcels; ++parcel) {
        offsets->SetValue(parcel, parcel);
        connectivity->SetValue(parcel, parcel);
    }
    offsets->SetValue(nParcels, nParcels);
    auto vertices = vtkSmartPointer<vtkCellArray>::New();
    vertices->SetData(offsets, connectivity);
    parcels->SetVerts(vertices);

    addFields(*parcels->GetPointData(), fields, nParcels, "writeParcelsVtp");
    writeAtomicallyWithVtk<vtkXMLPolyDataWriter>(path, *parcels, encoding);
}

namespace {
std::vector<FieldView> viewsOf(const std::vector<graph::SimulationState::OutputField>& fields) {
    std::vector<FieldView> out;
    for (const auto& f : fields) {
        if (f.real) out.push_back({f.name, f.components, f.real().data()});
        else if (f.integer) out.push_back({f.name, f.components, f.integer().data()});
    }
    return out;
}
} // namespace

void writeStateCellsVtu(const std::filesystem::path& path, const graph::SimulationState& state, VtkEncoding encoding) {
    writeCellsVtu(path, *state.mesh, viewsOf(state.cellFields), encoding);
}

void writeStateParcelsVtp(const std::filesystem::path& path, const graph::SimulationState& state, VtkEncoding encoding) {
    const auto flat = state.parcelPositions();
    std::vector<mesh::Vec3> positions(flat.size() / 3);
    for (std::size_t i = 0; i < positions.size(); ++i) positions[i] = mesh::Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
    writeParcelsVtp(path, positions, viewsOf(state.parcelFields), encoding);
}

} // namespace cgdem::io
