// Reading gmsh meshes into RawMesh: the case geometries, .msh round trips through gmsh's own writer in
// every supported format, a mixed-element mesh, and bad files that must be refused with a message that
// starts with the file and names the entity.
#include "TestFolder.hpp"
#include <gmsh.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include "mesh/GmshReader.hpp"
#include "mesh/InputError.hpp"

namespace fs = std::filesystem;
using namespace cgdem;
using namespace cgdem::mesh;

namespace {

const fs::path sourceDir = CGDEM_SOURCE_DIR;
const fs::path rectBed = sourceDir / "cases/rect_bed/rect_bed.geo";
const fs::path psri = sourceDir / "cases/psri_semicircular/psri.geo";

using cgdem::test::testFolder;

fs::path writeFile(const std::string& name, const std::string& text) {
    const fs::path path = testFolder() / name;
    std::ofstream out(path, std::ios::binary);
    out << text;
    return path;
}

const SurfaceGroup* findGroup(const RawMesh& mesh, const std::string& name) {
    for (const auto& group : mesh.surfaceGroups)
        if (group.name == name) return &group;
    return nullptr;
}

std::size_t faceCount(const SurfaceGroup& group) { return group.facePointOffsets.size() - 1; }

double tetVolume(const RawMesh& mesh, Index cell) {
    const Index* p = &mesh.cellPoints[static_cast<std::size_t>(mesh.cellPointOffsets[cell])];
    const Vec3& a = mesh.points[p[0]];
    return std::abs((mesh.points[p[1]] - a).dot((mesh.points[p[2]] - a).cross(mesh.points[p[3]] - a))) / 6.0;
}

// Area of a planar triangle or quadrangle (the quad split along a diagonal).
double faceArea(const RawMesh& mesh, const SurfaceGroup& group, std::size_t face) {
    const Index begin = group.facePointOffsets[face];
    const Index end = group.facePointOffsets[face + 1];
    const Vec3& origin = mesh.points[group.facePoints[begin]];
    double area = 0.0;
    for (Index corner = begin + 1; corner + 1 < end; ++corner)
        area += 0.5 * (mesh.points[group.facePoints[corner]] - origin)
                          .cross(mesh.points[group.facePoints[corner + 1]] - origin)
                          .norm();
    return area;
}

double groupArea(const RawMesh& mesh, const SurfaceGroup& group) {
    double area = 0.0;
    for (std::size_t face = 0; face < faceCount(group); ++face) area += faceArea(mesh, group, face);
    return area;
}

std::vector<Vec3> sortedCentroids(const RawMesh& mesh) {
    std::vector<Vec3> centroids;
    for (Index cell = 0; cell < mesh.nCells(); ++cell) {
        Vec3 sum = Vec3::Zero();
        for (Index corner = mesh.cellPointOffsets[cell]; corner < mesh.cellPointOffsets[cell + 1]; ++corner)
            sum += mesh.points[mesh.cellPoints[corner]];
        centroids.push_back(sum / (mesh.cellPointOffsets[cell + 1] - mesh.cellPointOffsets[cell]));
    }
    // Centroids of a structured mesh lie on a lattice: rounding to 1e-9 m makes the order robust.
    std::sort(centroids.begin(), centroids.end(), [](const Vec3& a, const Vec3& b) {
        const Vec3 ra = (a * 1e9).array().round(), rb = (b * 1e9).array().round();
        return std::lexicographical_compare(ra.data(), ra.data() + 3, rb.data(), rb.data() + 3);
    });
    return centroids;
}

// The refused file must produce an InputError starting with the file name and containing `entity`.
void expectRefused(const fs::path& file, const std::string& entity, const GmshOptions& options = {}) {
    try {
        readGmsh(file, options);
        ADD_FAILURE() << file << " was accepted; expected an InputError mentioning " << entity;
    } catch (const InputError& error) {
        const std::string message = error.what();
        EXPECT_EQ(message.rfind(file.string() + ":", 0), 0u) << message;
        EXPECT_NE(message.find(entity), std::string::npos) << "expected \"" << entity << "\" in: " << message;
    }
}

const std::string format22 = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
const std::string unitTetNodes = "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n";

} // namespace

TEST(GmshReader, RectBedStructuredHexahedra) {
    const double size = 0.025;
    const RawMesh mesh = readGmsh(rectBed, {.size = size, .elements = "hex", .threads = 1});
    const long across = std::lround(0.15 / size);
    const long along = std::lround(0.7 / size);
    ASSERT_EQ(mesh.nCells(), across * across * along);
    for (CellType type : mesh.cellTypes) EXPECT_EQ(type, CellType::Hexa);
    EXPECT_EQ(mesh.points.size(), static_cast<std::size_t>((across + 1) * (across + 1) * (along + 1)));
    EXPECT_EQ(mesh.pointTags.size(), mesh.points.size());
    EXPECT_EQ(mesh.cellTags.size(), static_cast<std::size_t>(mesh.nCells()));
    EXPECT_EQ(mesh.cellPointOffsets.back(), 8 * mesh.nCells());

    Vec3 lower = mesh.points.front(), upper = mesh.points.front();
    for (const Vec3& point : mesh.points) {
        lower = lower.cwiseMin(point);
        upper = upper.cwiseMax(point);
    }
    EXPECT_NEAR(lower.norm(), 0.0, 1e-12);
    EXPECT_NEAR((upper - Vec3(0.15, 0.15, 0.7)).norm(), 0.0, 1e-12);

    const SurfaceGroup* inlet = findGroup(mesh, "inlet");
    const SurfaceGroup* outlet = findGroup(mesh, "outlet");
    const SurfaceGroup* walls = findGroup(mesh, "walls");
    ASSERT_TRUE(inlet && outlet && walls);
    EXPECT_EQ(mesh.surfaceGroups.size(), 3u);
    EXPECT_EQ(faceCount(*inlet), static_cast<std::size_t>(across * across));
    EXPECT_EQ(faceCount(*outlet), static_cast<std::size_t>(across * across));
    EXPECT_EQ(faceCount(*walls), static_cast<std::size_t>(4 * across * along));
    EXPECT_EQ(inlet->facePoints.size(), 4 * faceCount(*inlet));
    for (Index point : inlet->facePoints) EXPECT_NEAR(mesh.points[point].z(), 0.0, 1e-12);
    for (Index point : outlet->facePoints) EXPECT_NEAR(mesh.points[point].z(), 0.7, 1e-12);
    EXPECT_NEAR(groupArea(mesh, *walls), 4 * 0.15 * 0.7, 1e-10);
}

TEST(GmshReader, RectBedTetrahedra) {
    const RawMesh mesh = readGmsh(rectBed, {.size = 0.03, .elements = "tet", .threads = 1});
    ASSERT_GT(mesh.nCells(), 0);
    double volume = 0.0;
    for (Index cell = 0; cell < mesh.nCells(); ++cell) {
        ASSERT_EQ(mesh.cellTypes[cell], CellType::Tetra);
        volume += tetVolume(mesh, cell);
    }
    EXPECT_NEAR(volume, 0.15 * 0.15 * 0.7, 1e-9);
    for (const char* name : {"inlet", "outlet", "walls"}) {
        const SurfaceGroup* group = findGroup(mesh, name);
        ASSERT_TRUE(group) << name;
        EXPECT_EQ(group->facePoints.size(), 3 * faceCount(*group)) << name;   // triangles only
    }
    EXPECT_NEAR(groupArea(mesh, *findGroup(mesh, "inlet")), 0.15 * 0.15, 1e-10);
    EXPECT_NEAR(groupArea(mesh, *findGroup(mesh, "outlet")), 0.15 * 0.15, 1e-10);
    EXPECT_NEAR(groupArea(mesh, *findGroup(mesh, "walls")), 4 * 0.15 * 0.7, 1e-10);
}

TEST(GmshReader, MshRoundTripInEveryFormat) {
    const double size = 0.05;
    const RawMesh reference = readGmsh(rectBed, {.size = size});
    struct Format {
        const char* file;
        double version;
        int binary;
    };
    const Format formats[] = {{"v41_ascii.msh", 4.1, 0}, {"v41_binary.msh", 4.1, 1}, {"v22_ascii.msh", 2.2, 0},
                              {"v22_binary.msh", 2.2, 1}};
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::onelab::setNumber("Parameters/size", {size});
    gmsh::open(rectBed.string());
    gmsh::model::mesh::generate(3);
    for (const Format& format : formats) {
        gmsh::option::setNumber("Mesh.MshFileVersion", format.version);
        gmsh::option::setNumber("Mesh.Binary", format.binary);
        gmsh::write((testFolder() / format.file).string());
    }
    gmsh::finalize();

    for (const Format& format : formats) {
        SCOPED_TRACE(format.file);
        const RawMesh mesh = readGmsh(testFolder() / format.file);
        EXPECT_EQ(mesh.points.size(), reference.points.size());
        ASSERT_EQ(mesh.nCells(), reference.nCells());
        EXPECT_EQ(mesh.cellPoints.size(), reference.cellPoints.size());
        ASSERT_EQ(mesh.surfaceGroups.size(), reference.surfaceGroups.size());
        for (const auto& group : reference.surfaceGroups) {
            const SurfaceGroup* read = findGroup(mesh, group.name);
            ASSERT_TRUE(read) << group.name;
            EXPECT_EQ(read->facePoints.size(), group.facePoints.size()) << group.name;
            EXPECT_NEAR(groupArea(mesh, *read), groupArea(reference, group), 1e-12) << group.name;
        }
        // gmsh may number nodes differently once written, so compare the same cells by their centroids.
        const auto readCentroids = sortedCentroids(mesh);
        const auto referenceCentroids = sortedCentroids(reference);
        for (std::size_t cell = 0; cell < readCentroids.size(); ++cell)
            ASSERT_LT((readCentroids[cell] - referenceCentroids[cell]).norm(), 1e-14);   // ASCII is %.16g
    }
}

TEST(GmshReader, MixedElementsAndUnusedPointsDropped) {
    // A unit hexahedron, a pyramid on its top face, a prism beside it, a tetrahedron beside the prism, a
    // bottom group with a quadrangle and a triangle, and node 99 that no element uses.
    const fs::path file = writeFile("mixed.msh", format22 + R"($PhysicalNames
2
2 1 "inlet"
3 2 "bed"
$EndPhysicalNames
$Nodes
14
1 0 0 0
2 1 0 0
3 1 1 0
4 0 1 0
5 0 0 1
6 1 0 1
7 1 1 1
8 0 1 1
9 0.5 0.5 1.5
10 2 0 0
11 2 0 1
12 2 1 0
13 2 1 1
99 5 5 5
$EndNodes
$Elements
6
1 2 2 1 1 2 10 3
2 3 2 1 1 1 2 3 4
3 5 2 2 1 1 2 3 4 5 6 7 8
4 7 2 2 1 5 6 7 8 9
5 6 2 2 1 2 10 3 6 11 7
6 4 2 2 1 10 12 3 13
$EndElements
)");
    const RawMesh mesh = readGmsh(file);
    ASSERT_EQ(mesh.nCells(), 4);
    std::map<CellType, std::int64_t> tagOf;
    for (Index cell = 0; cell < mesh.nCells(); ++cell) tagOf[mesh.cellTypes[cell]] = mesh.cellTags[cell];
    EXPECT_EQ(tagOf.at(CellType::Hexa), 3);
    EXPECT_EQ(tagOf.at(CellType::Pyramid), 4);
    EXPECT_EQ(tagOf.at(CellType::Prism), 5);
    EXPECT_EQ(tagOf.at(CellType::Tetra), 6);
    for (Index cell = 0; cell < mesh.nCells(); ++cell)
        EXPECT_EQ(mesh.cellPointOffsets[cell + 1] - mesh.cellPointOffsets[cell], nodesPerCell(mesh.cellTypes[cell]));
    EXPECT_EQ(mesh.points.size(), 13u);   // node 99 dropped
    EXPECT_EQ(std::set<std::int64_t>(mesh.pointTags.begin(), mesh.pointTags.end()).count(99), 0u);
    // Cell points refer to the compacted numbering: the pyramid apex keeps its coordinates.
    for (Index cell = 0; cell < mesh.nCells(); ++cell) {
        if (mesh.cellTypes[cell] != CellType::Pyramid) continue;
        const Index apex = mesh.cellPoints[static_cast<std::size_t>(mesh.cellPointOffsets[cell]) + 4];
        EXPECT_EQ(mesh.pointTags[apex], 9);
        EXPECT_EQ(mesh.points[apex], Vec3(0.5, 0.5, 1.5));
    }
    const SurfaceGroup* inlet = findGroup(mesh, "inlet");
    ASSERT_TRUE(inlet);
    EXPECT_EQ(inlet->tag, 1);
    ASSERT_EQ(faceCount(*inlet), 2u);
    EXPECT_EQ(inlet->facePoints.size(), 7u);
    EXPECT_NEAR(groupArea(mesh, *inlet), 1.5, 1e-12);
    EXPECT_EQ(std::set<std::int64_t>(inlet->elementTags.begin(), inlet->elementTags.end()),
              (std::set<std::int64_t>{1, 2}));
}

TEST(GmshReader, PsriColumnBoundingBox) {
    const double width = 0.2858, depth = 0.1517, height = 3.0;
    const RawMesh mesh = readGmsh(psri, {.size = 0.03});
    ASSERT_GT(mesh.nCells(), 0);
    Vec3 lower = mesh.points.front(), upper = mesh.points.front();
    for (const Vec3& point : mesh.points) {
        lower = lower.cwiseMin(point);
        upper = upper.cwiseMax(point);
    }
    EXPECT_NEAR(upper.x() - lower.x(), width, 1e-9);
    EXPECT_NEAR(lower.x(), -width / 2, 1e-9);
    EXPECT_NEAR(lower.y(), 0.0, 1e-12);   // the flat wall
    EXPECT_NEAR(upper.y(), depth, 1e-9);
    EXPECT_NEAR(lower.z(), 0.0, 1e-12);
    EXPECT_NEAR(upper.z(), height, 1e-9);
    // Every point lies inside the circle whose chord is the flat wall: R and c from width and depth.
    const double radius = (depth + width * width / 4 / depth) / 2;
    const double centre = depth - radius;
    for (const Vec3& point : mesh.points)
        ASSERT_LE(std::hypot(point.x(), point.y() - centre), radius * (1 + 1e-9));
    long hexahedra = 0;
    for (CellType type : mesh.cellTypes) {
        EXPECT_TRUE(type == CellType::Hexa || type == CellType::Prism);
        hexahedra += type == CellType::Hexa;
    }
    EXPECT_GT(hexahedra, 0.9 * mesh.nCells());   // hex-dominant
    for (const char* name : {"inlet", "outlet", "walls"}) EXPECT_TRUE(findGroup(mesh, name)) << name;
    EXPECT_NEAR(groupArea(mesh, *findGroup(mesh, "inlet")), groupArea(mesh, *findGroup(mesh, "outlet")), 1e-12);
}

TEST(GmshReader, RefusesBadMeshes) {
    expectRefused(writeFile("v3.msh", "$MeshFormat\n3.0 0 8\n$EndMeshFormat\n" + unitTetNodes),
                  "unsupported .msh version 3.0; expected 2.2 or 4.1");
    expectRefused(writeFile("truncated_nodes.msh", format22 + "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0"), "$Nodes");
    expectRefused(writeFile("truncated_elements.msh", format22 + unitTetNodes + "$Elements\n1\n1 4 2 1 1 1 2"),
                  "$Elements");
    expectRefused(writeFile("nodes_missing.msh", format22 + "$Elements\n1\n1 4 2 1 1 1 2 3 4\n$EndElements\n"),
                  "$Nodes");
    expectRefused(writeFile("undefined_node.msh",
                            format22 + unitTetNodes + "$Elements\n1\n1 4 2 1 1 1 2 3 9\n$EndElements\n"),
                  "element 1 references node 9, which $Nodes does not define");
    expectRefused(writeFile("nan.msh", format22 + "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 nan\n$EndNodes\n"
                                                  "$Elements\n1\n1 4 2 1 1 1 2 3 4\n$EndElements\n"),
                  "node 4 has a non-finite coordinate (0, 0, nan)");
    expectRefused(writeFile("surface_only.msh",
                            format22 + unitTetNodes + "$Elements\n1\n1 2 2 1 1 1 2 3\n$EndElements\n"),
                  "2-D mesh: no volume elements");
    expectRefused(writeFile("empty.msh", ""), "empty file");
    std::string garbage(4096, '\0');
    for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<char>((i * 2654435761u) >> 13);
    expectRefused(writeFile("garbage.msh", garbage), "not a gmsh .msh file");
    expectRefused(writeFile("tet10.msh", format22 + "$Nodes\n10\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 0.5 0 0\n"
                                                    "6 0.5 0.5 0\n7 0 0.5 0\n8 0 0 0.5\n9 0 0.5 0.5\n10 0.5 0 0.5\n"
                                                    "$EndNodes\n$Elements\n1\n1 11 2 1 1 1 2 3 4 5 6 7 8 9 10\n"
                                                    "$EndElements\n"),
                  "element 1 is a Tetrahedron 10, 10 nodes (gmsh type 11)");
    expectRefused(testFolder() / "does_not_exist.msh", "no such mesh file");
    expectRefused(writeFile("orphan_surface.msh",
                            format22 + "$PhysicalNames\n1\n2 1 \"inlet\"\n$EndPhysicalNames\n"
                                       "$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 3 3 3\n$EndNodes\n"
                                       "$Elements\n2\n1 4 2 2 1 1 2 3 4\n2 2 2 1 1 1 2 5\n$EndElements\n"),
                  "surface element 2 of group \"inlet\" uses node 5, which no volume element uses");
    expectRefused(writeFile("bad.geo", "Point(1) = {0, 0, 0;\n"), "gmsh could not parse the geometry");
    expectRefused(writeFile("mesh.stl", "solid x\nendsolid x\n"), "unsupported mesh file extension \".stl\"");
    expectRefused(rectBed, "unknown mesh elements \"quad\"", {.elements = "quad"});
}

TEST(GmshReader, AbsurdCountsAreRefusedQuickly) {
    const auto start = std::chrono::steady_clock::now();
    expectRefused(writeFile("absurd_v2.msh", format22 + "$Nodes\n1000000000000000\n1 0 0 0\n$EndNodes\n"
                                                       "$Elements\n0\n$EndElements\n"),
                  "1000000000000000 nodes");
    expectRefused(writeFile("absurd_v4.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 2000000 1 2000000\n"
                                             "3 1 0 2000000\n1\n0 0 0\n$EndNodes\n$Elements\n0 0 0 0\n$EndElements\n"),
                  "2000000 nodes");
    expectRefused(writeFile("absurd_elements.msh", format22 + unitTetNodes + "$Elements\n999999999\n1 4 2 1 1 1 2 3 "
                                                                             "4\n$EndElements\n"),
                  "999999999 elements");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, 1.0);
}

TEST(GmshReader, ReadsAgainAfterAFailure) {
    // gmsh 4.8 stays "busy" after an error in the same session; each read must start clean.
    expectRefused(writeFile("again_bad.msh", format22 + unitTetNodes + "$Elements\n1\n1 4 2 1 1 1 2 3 9\n$EndElements\n"),
                  "9");
    const RawMesh mesh = readGmsh(writeFile("again_good.msh",
                                            format22 + unitTetNodes + "$Elements\n1\n1 4 2 1 1 1 2 3 4\n$EndElements\n"));
    EXPECT_EQ(mesh.nCells(), 1);
    EXPECT_EQ(mesh.points.size(), 4u);
    EXPECT_NEAR(tetVolume(mesh, 0), 1.0 / 6.0, 1e-15);
}

TEST(GmshReader, GeometryWithoutParameters) {
    // A plain box that declares neither Parameters/size nor Parameters/hexahedra: size caps the element
    // size (Mesh.MeshSizeMax), "tet" works, "hex" cannot be honoured and is refused.
    const fs::path box = writeFile("plain_box.geo", R"(SetFactory("Built-in");
Point(1) = {0, 0, 0, 0.1};
e[] = Extrude{0.1, 0, 0}{ Point{1}; };
b[] = Extrude{0, 0.1, 0}{ Line{e[1]}; };
c[] = Extrude{0, 0, 0.3}{ Surface{b[1]}; };
Physical Surface("inlet") = {b[1]};
Physical Surface("outlet") = {c[0]};
Physical Surface("walls") = {c[2], c[3], c[4], c[5]};
Physical Volume("bed") = {c[1]};
)");
    const RawMesh coarse = readGmsh(box, {.size = 0.05, .elements = "tet"});
    const RawMesh fine = readGmsh(box, {.size = 0.025, .elements = "tet"});
    // Halving the edge length multiplies the tetrahedron count by about 8; demand at least 4.
    EXPECT_GT(fine.nCells(), 4 * coarse.nCells());
    double volume = 0.0;
    for (Index cell = 0; cell < fine.nCells(); ++cell) volume += tetVolume(fine, cell);
    EXPECT_NEAR(volume, 0.1 * 0.1 * 0.3, 1e-12);
    expectRefused(box, "gmsh made no hexahedra", {.size = 0.05, .elements = "hex"});

    const fs::path layered = writeFile("layered.geo", R"(SetFactory("Built-in");
Point(1) = {0, 0, 0, 0.05};
e[] = Extrude{0.1, 0, 0}{ Point{1}; Layers{2}; };
b[] = Extrude{0, 0.1, 0}{ Line{e[1]}; Layers{2}; Recombine; };
c[] = Extrude{0, 0, 0.3}{ Surface{b[1]}; Layers{6}; Recombine; };
Physical Volume("bed") = {c[1]};
)");
    EXPECT_EQ(readGmsh(layered).nCells(), 2 * 2 * 6);
    expectRefused(layered, "is a hexahedron", {.elements = "tet"});
}

TEST(GmshReader, RefusesTruncatedBinaryAndVersion4Errors) {
    // A binary 4.1 file cut in half: the pre-scan finds a section without its end marker.
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::onelab::setNumber("Parameters/size", {0.05});
    gmsh::open(rectBed.string());
    gmsh::model::mesh::generate(3);
    gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
    gmsh::option::setNumber("Mesh.Binary", 1);
    const fs::path whole = testFolder() / "whole_binary.msh";
    gmsh::write(whole.string());
    gmsh::finalize();
    std::ifstream in(whole, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 1000u);
    expectRefused(writeFile("half_binary.msh", bytes.substr(0, bytes.size() / 2)), "truncated file");

    // Version 4.1 ASCII with an element that names an undefined node: the pre-check names the line (gmsh
    // 4.8 says "Unknown node 7 in element 1" without one).
    expectRefused(writeFile("undefined_node_v41.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
                                                      "$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n"
                                                      "0 0 1\n$EndNodes\n$Elements\n1 1 1 1\n3 1 4 1\n1 1 2 3 7\n"
                                                      "$EndElements\n"),
                  "undefined_node_v41.msh:19: element 1 references node 7, which $Nodes does not define");
}
