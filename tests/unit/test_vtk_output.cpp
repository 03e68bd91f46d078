// Output for ParaView and machines: .vtu/.vtp written and read back through VTK's own readers, node order
// proven by VTK's cell volumes, the case.pvd series, atomic writes that fail loudly, summary.json.
#include "TestFolder.hpp"
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <csignal>
#include <fstream>
#include <functional>
#include <sstream>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <sys/resource.h>
#include <vtkCell.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkCellSizeFilter.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkVariant.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include "io/AtomicFile.hpp"
#include "io/PvdSeries.hpp"
#include "io/SummaryJson.hpp"
#include "io/VtkWriter.hpp"
#include "mesh/InputError.hpp"

namespace fs = std::filesystem;
using cgdem::mesh::CellType;
using cgdem::mesh::Index;
using cgdem::mesh::Vec3;
using cgdem::VtkEncoding;
using namespace cgdem::io;

namespace {

fs::path scratch(const std::string& name) {
    const fs::path folder = cgdem::test::testFolder() / name;
    fs::remove_all(folder);
    fs::create_directories(folder);
    return folder;
}

std::string readText(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

std::vector<std::string> folderEntries(const fs::path& folder) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// Four cells that share no points, one of each shape, each with its nodes in gmsh order and an
// analytic volume computed from its construction (not from the code under test).
struct HandMesh {
    cgdem::mesh::Mesh mesh;
    std::vector<double> analyticVolumes;
    std::vector<int> expectedVtkTypes;
};

HandMesh makeHandMesh() {
    HandMesh hand;
    auto& mesh = hand.mesh;
    auto addCell = [&](CellType type, const std::vector<Vec3>& nodes, double volume, int vtkType) {
        for (const Vec3& node : nodes) {
            mesh.cellPoints.push_back(mesh.nPoints());
            mesh.points.push_back(node);
        }
        mesh.cellTypes.push_back(type);
        mesh.cellPointOffsets.push_back(static_cast<Index>(mesh.cellPoints.size()));
        mesh.cellVolumes.push_back(volume);
        hand.analyticVolumes.push_back(volume);
        hand.expectedVtkTypes.push_back(vtkType);
    };

    // Hexahedron: a parallelepiped a x b x c whose top is sheared by (s, 0); volume a*b*c.
    {
        const double a = 2.0, b = 1.0, c = 0.5, s = 0.3;
        const Vec3 o(10.0, 0.0, 0.0), top(s, 0.0, c);
        addCell(CellType::Hexa,
                {o, o + Vec3(a, 0, 0), o + Vec3(a, b, 0), o + Vec3(0, b, 0), o + top, o + top + Vec3(a, 0, 0),
                 o + top + Vec3(a, b, 0), o + top + Vec3(0, b, 0)},
                a * b * c, VTK_HEXAHEDRON);
    }
    // Tetrahedron on edge vectors e1, e2, e3 (right-handed): volume det/6.
    {
        const Vec3 o(0.0, 5.0, 0.0), e1(0.7, 0.1, 0.0), e2(0.2, 0.9, 0.1), e3(0.1, 0.2, 1.3);
        addCell(CellType::Tetra, {o, o + e1, o + e2, o + e3}, e1.cross(e2).dot(e3) / 6.0, VTK_TETRA);
    }
    // Prism: triangle legs p, q in the xy plane, counter-clockwise seen from +z (gmsh order: bottom 0-1-2,
    // then the top 3-4-5 above it), height h; volume p*q/2*h.
    {
        const double p = 1.5, q = 0.8, h = 0.6;
        const Vec3 o(0.0, 0.0, 7.0), up(0.0, 0.0, h);
        addCell(CellType::Prism,
                {o, o + Vec3(p, 0, 0), o + Vec3(0, q, 0), o + up, o + Vec3(p, 0, 0) + up, o + Vec3(0, q, 0) + up},
                0.5 * p * q * h, VTK_WEDGE);
    }
    // Pyramid: square base of side L counter-clockwise seen from the apex at height H; volume L^2 H / 3.
    {
        const double L = 0.9, H = 1.1;
        const Vec3 o(-4.0, -4.0, 0.0);
        addCell(CellType::Pyramid,
                {o, o + Vec3(L, 0, 0), o + Vec3(L, L, 0), o + Vec3(0, L, 0), o + Vec3(L / 2, L / 2, H)},
                L * L * H / 3.0, VTK_PYRAMID);
    }
    return hand;
}

vtkSmartPointer<vtkUnstructuredGrid> readVtu(const fs::path& path) {
    auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkSmartPointer<vtkUnstructuredGrid> grid = reader->GetOutput();
    return grid;
}

vtkSmartPointer<vtkPolyData> readVtp(const fs::path& path) {
    auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkSmartPointer<vtkPolyData> parcels = reader->GetOutput();
    return parcels;
}

template <class Value>
void expectArrayEquals(vtkDataArray* array, const std::vector<Value>& expected, int components) {
    ASSERT_NE(array, nullptr);
    ASSERT_EQ(array->GetNumberOfComponents(), components);
    ASSERT_EQ(static_cast<std::size_t>(array->GetNumberOfValues()), expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k)
        EXPECT_EQ(array->GetComponent(static_cast<vtkIdType>(k) / components, static_cast<int>(k) % components),
                  static_cast<double>(expected[k]))
            << array->GetName() << " value " << k;
}

} // namespace

TEST(VtuWriter, RoundTripPointsCellsAndFieldsExactly) {
    const fs::path folder = scratch("vtu_round_trip");
    const HandMesh hand = makeHandMesh();
    const auto& mesh = hand.mesh;
    // Values that do not survive a decimal round trip at ASCII precision, to show the output is binary-exact.
    std::vector<double> pressure, velocity;
    std::vector<std::int32_t> cluster;
    for (Index cell = 0; cell < mesh.nCells(); ++cell) {
        pressure.push_back(101325.0 + std::sqrt(2.0) * cell);
        for (int d = 0; d < 3; ++d) velocity.push_back(std::cos(1.0 + cell * 3 + d) / 3.0);
        cluster.push_back(7 * cell - 3);
    }
    const fs::path file = folder / "gas_000001.vtu";
    writeCellsVtu(file, mesh,
                  {{"pressure", 1, pressure.data()}, {"gas_velocity", 3, velocity.data()}, {"cluster_id", 1, cluster.data()}});

    const std::string text = readText(file);
    // Inline base64 by default: the whole file is XML, with no raw section an XML parser could read into.
    EXPECT_NE(text.find("format=\"binary\""), std::string::npos);
    EXPECT_EQ(text.find("AppendedData"), std::string::npos);
    EXPECT_NE(text.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
    EXPECT_EQ(folderEntries(folder), std::vector<std::string>{"gas_000001.vtu"}) << "temp file left behind";

    const auto grid = readVtu(file);
    ASSERT_EQ(grid->GetNumberOfPoints(), mesh.nPoints());
    for (Index point = 0; point < mesh.nPoints(); ++point) {
        double xyz[3];
        grid->GetPoint(point, xyz);
        for (int d = 0; d < 3; ++d) EXPECT_EQ(xyz[d], mesh.points[point][d]) << "point " << point;
    }
    ASSERT_EQ(grid->GetNumberOfCells(), mesh.nCells());
    for (Index cell = 0; cell < mesh.nCells(); ++cell) {
        EXPECT_EQ(grid->GetCellType(cell), hand.expectedVtkTypes[cell]) << "cell " << cell;
        vtkIdType count = 0;
        const vtkIdType* ids = nullptr;
        grid->GetCellPoints(cell, count, ids);
        ASSERT_EQ(count, mesh.cellPointOffsets[cell + 1] - mesh.cellPointOffsets[cell]);
        std::vector<vtkIdType> written(ids, ids + count);
        std::vector<vtkIdType> original(mesh.cellPoints.begin() + mesh.cellPointOffsets[cell],
                                        mesh.cellPoints.begin() + mesh.cellPointOffsets[cell + 1]);
        // gmsh and VTK agree on tetra, hexahedron and pyramid node order; the prism's order is proven
        // through VTK's volumes and faces below.
        if (mesh.cellTypes[cell] != CellType::Prism) {
            EXPECT_EQ(written, original) << "cell " << cell;
        }
        std::sort(written.begin(), written.end());
        std::sort(original.begin(), original.end());
        EXPECT_EQ(written, original) << "cell " << cell;
    }
    vtkCellData* cellData = grid->GetCellData();
    ASSERT_NE(cellData->GetArray("cluster_id"), nullptr);
    EXPECT_EQ(cellData->GetArray("pressure")->GetDataType(), VTK_DOUBLE);
    EXPECT_EQ(cellData->GetArray("cluster_id")->GetDataType(), VTK_TYPE_INT32);
    expectArrayEquals(cellData->GetArray("pressure"), pressure, 1);
    expectArrayEquals(cellData->GetArray("gas_velocity"), velocity, 3);
    expectArrayEquals(cellData->GetArray("cluster_id"), cluster, 1);
}

TEST(VtuWriter, VtkCellVolumesMatchAnalyticVolumes) {
    // vtkCellSizeFilter sums signed tetra volumes of VTK's own decomposition of each cell, so a wrong node
    // order (notably gmsh prism vs VTK wedge) shows up as a negative or wrong volume.
    const fs::path folder = scratch("vtu_volumes");
    const HandMesh hand = makeHandMesh();
    const fs::path file = folder / "cells.vtu";
    writeCellsVtu(file, hand.mesh, {{"cell_volume", 1, hand.mesh.cellVolumes.data()}});

    auto sizes = vtkSmartPointer<vtkCellSizeFilter>::New();
    sizes->SetInputData(readVtu(file));
    sizes->ComputeVertexCountOff();
    sizes->ComputeLengthOff();
    sizes->ComputeAreaOff();
    sizes->ComputeVolumeOn();
    sizes->Update();
    auto* result = vtkDataSet::SafeDownCast(sizes->GetOutputDataObject(0));
    ASSERT_NE(result, nullptr);
    vtkDataArray* volumes = result->GetCellData()->GetArray(sizes->GetVolumeArrayName());
    ASSERT_NE(volumes, nullptr);
    ASSERT_EQ(volumes->GetNumberOfTuples(), hand.mesh.nCells());
    for (Index cell = 0; cell < hand.mesh.nCells(); ++cell) {
        const double expected = hand.analyticVolumes[cell];
        EXPECT_GT(volumes->GetTuple1(cell), 0.0) << "cell " << cell << " is inverted in VTK";
        EXPECT_NEAR(volumes->GetTuple1(cell), expected, 1e-12 * expected) << "cell " << cell;
    }
}

TEST(VtuWriter, VtkFacesOfEveryCellPointOutward) {
    // VTK's own face tables (vtkCell::GetFace: what ParaView extracts and shades) must see the cell on the
    // inside: the right-hand (Newell) normal of each face points away from the cell's centroid.
    const fs::path folder = scratch("vtu_faces");
    const HandMesh hand = makeHandMesh();
    writeCellsVtu(folder / "cells.vtu", hand.mesh, {});
    const auto grid = readVtu(folder / "cells.vtu");
    for (vtkIdType cellId = 0; cellId < grid->GetNumberOfCells(); ++cellId) {
        vtkCell* cell = grid->GetCell(cellId);
        Vec3 centroid = Vec3::Zero();
        for (vtkIdType k = 0; k < cell->GetNumberOfPoints(); ++k) centroid += Vec3(cell->GetPoints()->GetPoint(k));
        centroid /= static_cast<double>(cell->GetNumberOfPoints());
        ASSERT_GT(cell->GetNumberOfFaces(), 0);
        for (int f = 0; f < cell->GetNumberOfFaces(); ++f) {
            vtkCell* face = cell->GetFace(f);
            const vtkIdType n = face->GetNumberOfPoints();
            Vec3 normal = Vec3::Zero(), faceCentre = Vec3::Zero();
            for (vtkIdType k = 0; k < n; ++k) {
                const Vec3 a(face->GetPoints()->GetPoint(k)), b(face->GetPoints()->GetPoint((k + 1) % n));
                normal += a.cross(b);
                faceCentre += a;
            }
            faceCentre /= static_cast<double>(n);
            EXPECT_GT(normal.dot(faceCentre - centroid), 0.0) << "cell " << cellId << " face " << f << " points inward";
        }
    }
}

TEST(VtuWriter, RejectsMalformedFieldsWithoutWriting) {
    const fs::path folder = scratch("vtu_bad_field");
    const HandMesh hand = makeHandMesh();
    const std::vector<double> values(8 * 3, 1.0);
    EXPECT_THROW(writeCellsVtu(folder / "a.vtu", hand.mesh, {{"two", 2, values.data()}}), std::invalid_argument);
    EXPECT_THROW(writeCellsVtu(folder / "a.vtu", hand.mesh, {{"p", 1, values.data()}, {"p", 1, values.data()}}),
                 std::invalid_argument);
    EXPECT_THROW(writeCellsVtu(folder / "a.vtu", hand.mesh, {{"p", 1, static_cast<const double*>(nullptr)}}),
                 std::invalid_argument);
    EXPECT_TRUE(folderEntries(folder).empty());
}

// Writes 57 parcels with values that do not survive a decimal round trip and reads them back with VTK.
static void expectParcelsRoundTripExactly(VtkEncoding encoding, const fs::path& folder) {
    const std::size_t nParcels = 57;
    std::vector<Vec3> positions;
    std::vector<double> diameter, velocity;
    std::vector<std::int64_t> id;
    for (std::size_t k = 0; k < nParcels; ++k) {
        positions.emplace_back(std::sin(0.1 * k) / 7.0, 0.001 * k, std::exp(-0.01 * k));
        diameter.push_back(1.52e-3 * (1.0 + 1e-3 * std::sqrt(static_cast<double>(k))));
        for (int d = 0; d < 3; ++d) velocity.push_back(std::cos(0.3 * k + d) / 3.0);
        id.push_back((std::int64_t{1} << 40) + static_cast<std::int64_t>(k));   // beyond 32 bits
    }
    const fs::path file = folder / "parcels_000001.vtp";
    writeParcelsVtp(file, positions,
                    {{"diameter", 1, diameter.data()}, {"velocity", 3, velocity.data()}, {"id", 1, id.data()}},
                    encoding);
    EXPECT_EQ(folderEntries(folder), std::vector<std::string>{"parcels_000001.vtp"});
    const std::string text = readText(file);
    if (encoding == VtkEncoding::Inline) {
        EXPECT_NE(text.find("format=\"binary\""), std::string::npos);
        EXPECT_EQ(text.find("AppendedData"), std::string::npos);
    } else {
        EXPECT_NE(text.find("format=\"appended\""), std::string::npos);
        EXPECT_NE(text.find("encoding=\"raw\""), std::string::npos);
    }

    const auto parcels = readVtp(file);
    ASSERT_EQ(parcels->GetNumberOfPoints(), static_cast<vtkIdType>(nParcels));
    EXPECT_EQ(parcels->GetNumberOfVerts(), static_cast<vtkIdType>(nParcels));
    for (std::size_t k = 0; k < nParcels; ++k) {
        double xyz[3];
        parcels->GetPoint(static_cast<vtkIdType>(k), xyz);
        for (int d = 0; d < 3; ++d) EXPECT_EQ(xyz[d], positions[k][d]);
    }
    vtkPointData* pointData = parcels->GetPointData();
    expectArrayEquals(pointData->GetArray("diameter"), diameter, 1);
    expectArrayEquals(pointData->GetArray("velocity"), velocity, 3);
    vtkDataArray* ids = pointData->GetArray("id");
    ASSERT_NE(ids, nullptr);
    EXPECT_EQ(ids->GetDataType(), VTK_TYPE_INT64);
    for (std::size_t k = 0; k < nParcels; ++k)
        EXPECT_EQ(ids->GetVariantValue(static_cast<vtkIdType>(k)).ToTypeInt64(), id[k]);
}

TEST(VtpWriter, RoundTripParcelsExactly) { expectParcelsRoundTripExactly(VtkEncoding::Inline, scratch("vtp_round_trip")); }

// output.vtk_encoding = "appended" keeps the raw appended layout for readers that take it.
TEST(VtpWriter, AppendedEncodingRoundTripsExactlyToo) {
    expectParcelsRoundTripExactly(VtkEncoding::Appended, scratch("vtp_round_trip_appended"));
}

TEST(VtpWriter, NoParcelsIsAValidEmptyFile) {
    const fs::path folder = scratch("vtp_empty");
    writeParcelsVtp(folder / "parcels.vtp", {}, {{"diameter", 1, static_cast<const double*>(nullptr)}});
    const auto parcels = readVtp(folder / "parcels.vtp");
    EXPECT_EQ(parcels->GetNumberOfPoints(), 0);
    EXPECT_NE(parcels->GetPointData()->GetArray("diameter"), nullptr);
}

namespace {

struct ParsedDataSet {
    double time_s;
    std::string part, name, file;
};

// Parses a .pvd with VTK's XML parser, independently of PvdSeries::load.
std::vector<ParsedDataSet> parsePvd(const fs::path& path) {
    auto parser = vtkSmartPointer<vtkXMLDataParser>::New();
    parser->SetFileName(path.c_str());
    EXPECT_EQ(parser->Parse(), 1);
    vtkXMLDataElement* root = parser->GetRootElement();
    EXPECT_STREQ(root->GetName(), "VTKFile");
    EXPECT_STREQ(root->GetAttribute("type"), "Collection");
    vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
    EXPECT_NE(collection, nullptr);
    std::vector<ParsedDataSet> dataSets;
    for (int k = 0; collection && k < collection->GetNumberOfNestedElements(); ++k) {
        vtkXMLDataElement* element = collection->GetNestedElement(k);
        EXPECT_STREQ(element->GetName(), "DataSet");
        ParsedDataSet dataSet{};
        EXPECT_EQ(element->GetScalarAttribute("timestep", dataSet.time_s), 1);
        dataSet.part = element->GetAttribute("part");
        dataSet.name = element->GetAttribute("name");
        dataSet.file = element->GetAttribute("file");
        dataSets.push_back(dataSet);
    }
    return dataSets;
}

} // namespace

TEST(PvdSeries, ListsTimesPartsAndRelativeFilesInOrder) {
    const fs::path folder = scratch("pvd_series");
    const fs::path pvd = folder / "case.pvd";
    // A stale series from an earlier run in the same folder must not survive a fresh start.
    writeFileAtomically(pvd, "stale");
    PvdSeries series(pvd);
    EXPECT_TRUE(parsePvd(pvd).empty());

    const std::vector<double> times{0.0, 0.1 + 0.2, 0.6000000000000001};   // not exact in 6 decimals
    for (std::size_t k = 0; k < times.size(); ++k) {
        series.add(times[k], folder / fmt::format("gas_{:06}.vtu", k), "gas");
        series.add(times[k], folder / "parcels" / fmt::format("parcels_{:06}.vtp", k), "parcels");
    }
    const auto parsed = parsePvd(pvd);
    ASSERT_EQ(parsed.size(), 2 * times.size());
    for (std::size_t k = 0; k < times.size(); ++k) {
        EXPECT_EQ(parsed[2 * k].time_s, times[k]);
        EXPECT_EQ(parsed[2 * k].part, "0");
        EXPECT_EQ(parsed[2 * k].name, "gas");
        EXPECT_EQ(parsed[2 * k].file, fmt::format("gas_{:06}.vtu", k));
        EXPECT_EQ(parsed[2 * k + 1].time_s, times[k]);
        EXPECT_EQ(parsed[2 * k + 1].part, "1");
        EXPECT_EQ(parsed[2 * k + 1].name, "parcels");
        EXPECT_EQ(parsed[2 * k + 1].file, fmt::format("parcels/parcels_{:06}.vtp", k));
    }
    EXPECT_EQ(folderEntries(folder), std::vector<std::string>{"case.pvd"});

    EXPECT_THROW(series.add(0.1, folder / "gas_late.vtu", "gas"), std::invalid_argument);

    // Restart: load, drop the outputs after the checkpoint time, continue.
    PvdSeries restarted = PvdSeries::load(pvd);
    ASSERT_EQ(restarted.entries().size(), series.entries().size());
    for (std::size_t k = 0; k < series.entries().size(); ++k) {
        EXPECT_EQ(restarted.entries()[k].time_s, series.entries()[k].time_s);
        EXPECT_EQ(restarted.entries()[k].file, series.entries()[k].file);
        EXPECT_EQ(restarted.entries()[k].part, series.entries()[k].part);
    }
    restarted.dropAfter(times[1]);
    restarted.add(0.45, folder / "gas_r.vtu", "gas");
    const auto afterRestart = parsePvd(pvd);
    ASSERT_EQ(afterRestart.size(), 5u);
    EXPECT_EQ(afterRestart[3].time_s, times[1]);
    EXPECT_EQ(afterRestart[4].time_s, 0.45);
    EXPECT_EQ(afterRestart[4].part, "0");
    EXPECT_EQ(afterRestart[4].file, "gas_r.vtu");
}

TEST(PvdSeries, LoadRejectsWhatIsNotACollection) {
    const fs::path folder = scratch("pvd_bad");
    writeFileAtomically(folder / "broken.pvd", "<VTKFile type=\"Collection\"><Collection>");
    writeFileAtomically(folder / "grid.pvd", "<VTKFile type=\"UnstructuredGrid\"></VTKFile>");
    for (const char* name : {"broken.pvd", "grid.pvd", "missing.pvd"}) {
        const fs::path path = folder / name;
        try {
            PvdSeries::load(path);
            ADD_FAILURE() << name << " was accepted";
        } catch (const cgdem::InputError& error) {
            EXPECT_EQ(std::string(error.what()).rfind(path.string() + ":", 0), 0u) << error.what();
        }
    }
}

TEST(AtomicFile, ReplacesContentsAndLeavesNoTempFile) {
    const fs::path folder = scratch("atomic_replace");
    writeFileAtomically(folder / "a.txt", "first version");
    writeFileAtomically(folder / "a.txt", "second");
    EXPECT_EQ(readText(folder / "a.txt"), "second");
    EXPECT_EQ(folderEntries(folder), std::vector<std::string>{"a.txt"});
}

TEST(AtomicFile, FailingWriterKeepsThePreviousFile) {
    const fs::path folder = scratch("atomic_writer_throws");
    writeFileAtomically(folder / "a.vtu", "previous");
    struct WriterFailed {};
    EXPECT_THROW(writeFileAtomicallyWith(folder / "a.vtu",
                                         [](const fs::path& temp) {
                                             std::ofstream(temp) << "half a fi";
                                             throw WriterFailed{};
                                         }),
                 WriterFailed);
    EXPECT_EQ(readText(folder / "a.vtu"), "previous");
    EXPECT_EQ(folderEntries(folder), std::vector<std::string>{"a.vtu"});
}

TEST(AtomicFile, UnwritableFolderThrowsOutputErrorNamingPathAndReason) {
    // Tests run as root, which ignores permission bits; a path below a regular file fails for anyone.
    const fs::path folder = scratch("atomic_unwritable");
    writeFileAtomically(folder / "somefile", "I am a file, not a folder");
    const fs::path target = folder / "somefile" / "x.vtu";
    const std::string reason = std::strerror(ENOTDIR);
    const HandMesh hand = makeHandMesh();
    const std::vector<Vec3> positions{Vec3(0, 0, 0)};

    std::vector<std::function<void()>> attempts{
        [&] { writeFileAtomically(target, "contents"); },
        [&] { writeCellsVtu(target, hand.mesh, {}); },
        [&] { writeParcelsVtp(target, positions, {}); },
        [&] {
            SummaryJson summary;
            summary.set("case", "x");
            summary.write(target);
        },
        [&] { PvdSeries series(target); },
    };
    for (std::size_t k = 0; k < attempts.size(); ++k) {
        try {
            attempts[k]();
            ADD_FAILURE() << "attempt " << k << " did not throw";
        } catch (const OutputError& error) {
            const std::string message = error.what();
            EXPECT_EQ(message.rfind(target.string() + ":", 0), 0u) << message;
            EXPECT_NE(message.find(reason), std::string::npos) << message;
        }
    }
    EXPECT_EQ(folderEntries(folder), std::vector<std::string>{"somefile"});
}

TEST(AtomicFile, WriteFailureMidFileThrowsAndLeavesNothingPartial) {
    // A file-size limit makes write() fail part-way (EFBIG), the same path through the code as a full disk
    // (ENOSPC) without needing one.
    const fs::path folder = scratch("atomic_too_large");
    writeFileAtomically(folder / "big.txt", "old");
    const std::string large(1 << 20, 'x');
    std::vector<Vec3> positions(20000, Vec3(0.1, 0.2, 0.3));
    std::vector<double> noise;
    for (std::size_t k = 0; k < positions.size(); ++k) noise.push_back(std::sin(1e3 * k));   // incompressible

    rlimit saved{};
    ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
    const auto previousHandler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limited = saved;
    limited.rlim_cur = 64 * 1024;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &limited), 0);
    std::string plainMessage, vtkMessage;
    bool plainThrew = false, vtkThrew = false;
    try {
        writeFileAtomically(folder / "big.txt", large);
    } catch (const OutputError& error) {
        plainThrew = true;
        plainMessage = error.what();
    }
    try {
        writeParcelsVtp(folder / "big.vtp", positions, {{"noise", 1, noise.data()}});
    } catch (const OutputError& error) {
        vtkThrew = true;
        vtkMessage = error.what();
    }
    setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, previousHandler);

    ASSERT_TRUE(plainThrew);
    EXPECT_EQ(plainMessage.rfind((folder / "big.txt").string() + ":", 0), 0u) << plainMessage;
    EXPECT_NE(plainMessage.find(std::strerror(EFBIG)), std::string::npos) << plainMessage;
    ASSERT_TRUE(vtkThrew);
    EXPECT_EQ(vtkMessage.rfind((folder / "big.vtp").string() + ":", 0), 0u) << vtkMessage;
    EXPECT_EQ(readText(folder / "big.txt"), "old");
    EXPECT_EQ(folderEntries(folder), std::vector<std::string>{"big.txt"});
}

TEST(SummaryJson, RoundTripsTheContractKeys) {
    const fs::path folder = scratch("summary");
    SummaryJson summary;
    EXPECT_EQ(summary.missingContractKeys(), SummaryJson::contractKeys());

    const double third = 1.0 / 3.0;
    summary.set("case", "bubbling_bed");
    summary.set("threads", 2);
    summary.set("wall_time_s", 12.5 + third);
    summary.set("mesh.cells", 1200);
    summary.set("mesh.faces", 3900);
    summary.set("mesh.volume_m3", 0.15 * 0.15 * 0.9);
    summary.set("parcels", 41063);
    summary.set("particles_represented", 41063.0 * 27.0);
    summary.set("scale_factor", 3.0);
    summary.set("time.end_s", 20.0);
    summary.set("time.steps_gas", 400000);
    summary.set("time.steps_dem", 4000000);
    summary.set("time.dt_gas_s", 5e-5);
    summary.set("time.dt_dem_s", 5e-6);
    summary.set("task_time_s.dem_contacts", 3.25);
    summary.set("bed.mean_height_m", 0.1 + third / 10);
    summary.set("bed.rms_height_m", 0.01);
    summary.set("bed.window_s", {5.0, 20.0});
    summary.set({"pressure", "p0.5", "mean_pa"}, 1234.5);   // a tap name with a dot
    summary.set({"pressure", "p0.5", "std_pa"}, 56.25);
    summary.set("voidage_profile.z_m", std::vector<double>{0.0, 0.1, 0.2});
    summary.set("voidage_profile.voidage", std::vector<double>{0.42, 0.45 + third / 100, 1.0});
    summary.set("conservation.parcels_lost", 0);
    summary.set("conservation.gas_mass_imbalance_rel", 1e-12);
    summary.set("health.nan", false);
    summary.set("health.max_overlap_rel", 0.004);
    summary.set("health.min_voidage", std::nan(""));
    EXPECT_TRUE(summary.missingContractKeys().empty());
    EXPECT_THROW(summary.set("case.name", "x"), std::invalid_argument);   // "case" holds a string
    EXPECT_THROW(summary.set("mesh..cells", 1), std::invalid_argument);

    const fs::path file = folder / "summary.json";
    summary.write(file);
    EXPECT_EQ(folderEntries(folder), std::vector<std::string>{"summary.json"});
    std::ifstream in(file);
    const nlohmann::json parsed = nlohmann::json::parse(in);
    EXPECT_EQ(parsed.at("case"), "bubbling_bed");
    EXPECT_EQ(parsed.at("threads").get<int>(), 2);
    EXPECT_EQ(parsed.at("wall_time_s").get<double>(), 12.5 + third);
    EXPECT_EQ(parsed.at("mesh").at("volume_m3").get<double>(), 0.15 * 0.15 * 0.9);
    EXPECT_EQ(parsed.at("time").at("steps_dem").get<std::int64_t>(), 4000000);
    EXPECT_EQ(parsed.at("bed").at("window_s"), nlohmann::json({5.0, 20.0}));
    EXPECT_EQ(parsed.at("pressure").at("p0.5").at("mean_pa").get<double>(), 1234.5);
    EXPECT_EQ(parsed.at("voidage_profile").at("voidage").at(1).get<double>(), 0.45 + third / 100);
    EXPECT_TRUE(parsed.at("health").at("min_voidage").is_null()) << "NaN must become null, not invalid JSON";

    const SummaryJson reread = SummaryJson::read(file);
    EXPECT_TRUE(reread.missingContractKeys().empty());
    EXPECT_EQ(reread.at("bed.mean_height_m").get<double>(), 0.1 + third / 10);
    EXPECT_THROW(reread.at("bed.nonexistent"), std::out_of_range);

    writeFileAtomically(folder / "bad.json", "{\"case\": ");
    EXPECT_THROW(SummaryJson::read(folder / "bad.json"), cgdem::InputError);
}
