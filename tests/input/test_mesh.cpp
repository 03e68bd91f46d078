// Bad gmsh meshes through the real `cgdem check`: each one exits 1 with
// one stderr line "error: <file>.msh: ..." naming the section, element or node and what was expected,
// under a 4 GiB address-space limit (an absurd count must be refused, not allocated) and a time limit.
// The one-tetrahedron mesh they are made from passes `cgdem check`.
#include "TestFolder.hpp"
#include <cstdint>
#include <cstring>

#include "CliRun.hpp"

using namespace cgdem::inputtest;

namespace {

const std::string kCase = "[mesh]\nfile = \"mesh.msh\"\n\n[boundary.walls]\ntype = \"wall\"\n\n[particles]\ndiameter = 0.02\n"
                          "count = 10\ncount_of = \"parcels\"\nfill = \"box [0.05,0.05,0.05] [0.3,0.3,0.3]\"\n";

template <class T>
void put(std::string& out, T value) {
    out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

// The one-tetrahedron mesh as binary .msh 2.2 (gmsh reference manual, "MSH file format version 2"):
// after each section header the data is raw ints and doubles in the machine's byte order.
std::string binaryTet(int elementCountInBlockHeader = 1, int lastNode = 4) {
    std::string out = "$MeshFormat\n2.2 1 8\n";
    put<std::int32_t>(out, 1);
    out += "\n$EndMeshFormat\n$PhysicalNames\n2\n2 1 \"walls\"\n3 2 \"fluid\"\n$EndPhysicalNames\n$Nodes\n4\n";
    const double xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int n = 0; n < 4; ++n) {
        put<std::int32_t>(out, n + 1);
        for (double c : xyz[n]) put(out, c);
    }
    out += "\n$EndNodes\n$Elements\n5\n";
    // Four triangles of group 1, one header for the block: type, count, tags per element.
    put<std::int32_t>(out, 2);
    put<std::int32_t>(out, 4);
    put<std::int32_t>(out, 2);
    const int triangles[4][3] = {{1, 3, 2}, {1, 2, 4}, {1, 4, 3}, {2, 3, 4}};
    for (int t = 0; t < 4; ++t) {
        put<std::int32_t>(out, t + 1);
        put<std::int32_t>(out, 1);
        put<std::int32_t>(out, 1);
        for (int n : triangles[t]) put<std::int32_t>(out, n);
    }
    put<std::int32_t>(out, 4);
    put<std::int32_t>(out, elementCountInBlockHeader);
    put<std::int32_t>(out, 2);
    for (int v : {5, 2, 1, 1, 2, 3, lastNode}) put<std::int32_t>(out, v);
    out += "\n$EndElements\n";
    return out;
}

// The same tetrahedron as ASCII .msh 4.1: entities, then nodes and elements in entity blocks.
const std::string kTet41 = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
1
2 1 "walls"
$EndPhysicalNames
$Entities
0 0 1 1
1 0 0 0 1 1 1 1 1 0
1 0 0 0 1 1 1 0 1 1
$EndEntities
$Nodes
1 4 1 4
3 1 0 4
1
2
3
4
0 0 0
1 0 0
0 1 0
0 0 1
$EndNodes
$Elements
2 5 1 5
2 1 2 4
1 1 3 2
2 1 2 4
3 1 4 3
4 2 3 4
3 1 4 1
5 1 2 3 4
$EndElements
)";

struct BadMesh {
    BadMesh(std::string name, std::string msh, std::vector<std::string> expected, std::string toml = kCase)
        : name(std::move(name)), msh(std::move(msh)), expected(std::move(expected)), toml(std::move(toml)) {}
    std::string name;
    std::string msh;
    std::vector<std::string> expected;   // pieces of the message besides "<dir>/mesh.msh:"
    std::string toml;
};

std::ostream& operator<<(std::ostream& out, const BadMesh& bad) { return out << bad.name; }

std::string withElements(const std::string& count, const std::string& lines) {
    return kTetMsh.substr(0, kTetMsh.find("$Elements")) + "$Elements\n" + count + "\n" + lines + "$EndElements\n";
}

std::vector<BadMesh> badMeshes() {
    const std::string t = kTetMsh;
    const std::string bin = binaryTet();
    std::string noise(3000, '\0');
    for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = static_cast<char>((i * 2654435761u) >> 11);
    const std::string walls = "1 2 2 1 1 1 3 2\n2 2 2 1 1 1 2 4\n3 2 2 1 1 1 4 3\n4 2 2 1 1 2 3 4\n";
    // Two tetrahedra on either side of the triangle 1-2-3 and a third one on the same side as the second:
    // the face 1-2-3 is shared by three cells.
    const std::string nonManifoldNodes = "$Nodes\n6\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 0 0 -1\n6 0.2 0.2 2\n$EndNodes\n";
    std::string nonManifold = replaced(t, t.substr(t.find("$Nodes"), t.find("$Elements") - t.find("$Nodes")), nonManifoldNodes);
    nonManifold = nonManifold.substr(0, nonManifold.find("$Elements")) +
                  "$Elements\n3\n1 4 2 2 1 1 2 3 4\n2 4 2 2 1 1 3 2 5\n3 4 2 2 1 1 2 3 6\n$EndElements\n";
    // Two tetrahedra that touch at one node only: two regions.
    std::string twoRegions = replaced(t, t.substr(t.find("$Nodes"), t.find("$Elements") - t.find("$Nodes")),
                                      "$Nodes\n7\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 -1 0 0\n6 0 -1 0\n7 0 0 -1\n$EndNodes\n");
    twoRegions = twoRegions.substr(0, twoRegions.find("$Elements")) +
                 "$Elements\n10\n" + walls + "5 2 2 1 1 1 5 6\n6 2 2 1 1 1 6 7\n7 2 2 1 1 1 7 5\n8 2 2 1 1 5 7 6\n"
                 "9 4 2 2 1 1 2 3 4\n10 4 2 2 1 1 6 5 7\n$EndElements\n";
    return {
        // Format header.
        {"version_3_0", replaced(t, "2.2 0 8", "3.0 0 8"), {"unsupported .msh version 3.0; expected 2.2 or 4.1"}},
        {"version_1_0", replaced(t, "2.2 0 8", "1.0 0 8"), {"unsupported .msh version 1.0"}},
        {"version_4_0", replaced(t, "2.2 0 8", "4 0 8"), {"unsupported .msh version 4"}},
        {"file_type_2", replaced(t, "2.2 0 8", "2.2 2 8"), {"file type 2", "expected 0 (ASCII) or 1 (binary)"}},
        {"data_size_4", replaced(t, "2.2 0 8", "2.2 0 4"), {"data size 4", "expected 8"}},
        {"malformed_header", replaced(t, "2.2 0 8", "two point two"), {"malformed $MeshFormat header"}},
        {"binary_byte_order", replaced(bin, std::string("\x01\0\0\0", 4), std::string("\x02\0\0\0", 4)),
         {"byte-order integer is 2; expected 1"}},
        // Not a mesh at all.
        {"empty", "", {"empty file"}},
        {"blank", "   \n", {"does not start with $MeshFormat"}},
        {"text", "solid cube\nendsolid cube\n", {"not a gmsh .msh file"}},
        {"noise", noise, {"not a gmsh .msh file"}},
        {"only_format", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n", {"no $Nodes section"}},
        {"no_elements", t.substr(0, t.find("$Elements")), {"no $Elements section"}},
        // Truncated sections.
        {"truncated_format", "$MeshFormat\n2.2 0", {"truncated file: the $MeshFormat section has no $EndMeshFormat"}},
        {"truncated_nodes", t.substr(0, t.find("3 0 1 0")), {"truncated file: the $Nodes section has no $EndNodes"}},
        {"truncated_elements", t.substr(0, t.find("5 4 2")), {"the $Elements section has no $EndElements"}},
        {"truncated_physical_names", t.substr(0, t.find("3 2 \"fluid\"")), {"$PhysicalNames section has no $EndPhysicalNames"}},
        {"truncated_binary", bin.substr(0, bin.size() / 2), {"truncated file"}},
        {"truncated_v41", kTet41.substr(0, kTet41.find("0 1 0\n")), {"truncated file: the $Nodes section"}},
        {"fewer_nodes_than_declared", replaced(replaced(t, "$Nodes\n4\n", "$Nodes\n5\n"), "1 0 0 0", "1 0.0 0.0 0.0"),
         {"mesh.msh:15: $Nodes declares 5 nodes but lists only 4 before $EndNodes"}},
        {"more_nodes_than_declared", replaced(t, "$Nodes\n4\n", "$Nodes\n3\n"),
         {"mesh.msh:14: $Nodes lists more nodes than the 3 it declares"}},
        {"malformed_node_line", replaced(t, "3 0 1 0", "3 0 1"),
         {"mesh.msh:13: node line \"3 0 1\" is malformed; expected \"tag x y z\" (node 3 of 4)"}},
        {"duplicate_node_tag", replaced(t, "3 0 1 0", "2 0 1 0"), {"$Nodes defines node 2 twice"}},
        {"fewer_elements_than_declared", replaced(t, "$Elements\n5\n", "$Elements\n6\n"),
         {"mesh.msh:23: $Elements declares 6 elements but lists only 5 before $EndElements"}},
        {"more_elements_than_declared", replaced(t, "$Elements\n5\n", "$Elements\n4\n"),
         {"mesh.msh:22: $Elements lists more elements than the 4 it declares"}},
        {"cell_with_three_nodes", replaced(t, "5 4 2 2 1 1 2 3 4", "5 4 2 2 1 1 2 3"),
         {"mesh.msh:22: element 5 of gmsh type 4 lists 3 nodes after its 2 tags; expected 4"}},
        {"malformed_element_line", replaced(t, "5 4 2 2 1 1 2 3 4", "5 x"), {"mesh.msh:22: element line \"5 x\" is malformed"}},
        {"binary_block_overruns_elements", binaryTet(100000),
         {"binary $Elements block of 100000 elements of gmsh type 4 with 2 tags each does not fit the 5 elements declared (4 "
          "already read)"}},
        {"binary_undefined_node", binaryTet(1, 9), {"element 5 references node 9, which $Nodes does not define"}},
        // Undefined node tags.
        {"undefined_node_in_cell", replaced(t, "5 4 2 2 1 1 2 3 4", "5 4 2 2 1 1 2 3 9"),
         {"mesh.msh:22: element 5 references node 9, which $Nodes does not define"}},
        {"undefined_node_in_face", replaced(t, "4 2 2 1 1 2 3 4", "4 2 2 1 1 2 3 8"),
         {"mesh.msh:21: element 4 references node 8, which $Nodes does not define"}},
        {"undefined_node_v41", replaced(kTet41, "5 1 2 3 4", "5 1 2 3 7"),
         {"mesh.msh:33: element 5 references node 7, which $Nodes does not define"}},
        {"short_element_v41", replaced(kTet41, "5 1 2 3 4", "5 1 2 3"),
         {"mesh.msh:33: element line \"5 1 2 3\" of $Elements block 2 is malformed; expected a tag and the 4 nodes of "
          "gmsh type 4"}},
        {"unknown_type_v41", replaced(kTet41, "3 1 4 1\n", "3 1 99 1\n"), {"$Elements block 2 has gmsh element type 99"}},
        // Section markers gmsh would read where cgdem's scan sees data or another section.
        {"marker_inside_section", replaced(t, "3 0 1 0\n", "3 0 1 0\n$Elements\n"),
         {"mesh.msh:14: line \"$Elements\" inside the $Nodes section, before its $EndNodes"}},
        {"marker_with_suffix", replaced(t, "$Nodes\n", "$Nodes2\n"),
         {"section marker $Nodes2 is not $Nodes, but gmsh would read it as that"}},
        {"header_with_trailing_bytes", replaced(t, "$Nodes\n4\n", "$Nodes\n4 x\n"),
         {"$Nodes header \"4 x\" has more than its 1 count on the line"}},
        // Absurd counts: refused before anything is allocated for them.
        {"node_count_beyond_section", replaced(t, "$Nodes\n4\n", "$Nodes\n5\n"),
         {"$Nodes declares 5 nodes, but the section holds only 34 bytes (at least 8 per entry): the file is truncated or corrupt"}},
        {"absurd_node_count", replaced(t, "$Nodes\n4\n", "$Nodes\n1000000000000000\n"),
         {"$Nodes declares 1000000000000000 nodes", "more than the 2147483647 the solver can index"}},
        {"large_node_count", replaced(t, "$Nodes\n4\n", "$Nodes\n100000000\n"),
         {"$Nodes declares 100000000 nodes, but the section holds only", "truncated or corrupt"}},
        {"absurd_element_count", replaced(t, "$Elements\n5\n", "$Elements\n999999999\n"), {"999999999 elements"}},
        {"absurd_physical_names", replaced(t, "$PhysicalNames\n2\n", "$PhysicalNames\n4000000000\n"),
         {"$PhysicalNames declares 4000000000 physical names"}},
        {"absurd_v41_nodes", replaced(kTet41, "1 4 1 4\n3 1 0 4", "1 4000000 1 4000000\n3 1 0 4000000"), {"4000000 nodes"}},
        {"absurd_v41_block_count", replaced(kTet41, "3 1 0 4\n", "3 1 0 4000000\n"),
         {"$Nodes block 1 declares 4000000 entries, more than the 4 left of the 4 its header declares"}},
        {"absurd_v41_element_block", replaced(kTet41, "3 1 4 1\n", "3 1 4 100000\n"),
         {"$Elements block 2 declares 100000 entries, more than the 1 left of the 5 its header declares"}},
        {"v41_entity_count_beyond_line", replaced(kTet41, "1 0 0 0 1 1 1 1 1 0\n", "1 0 0 0 1 1 1 5 1 0\n"),
         {"mesh.msh:10: $Entities entity 1 declares 5 physical tags, but its line lists 2"}},
        {"periodic_section", kTetMsh + "$Periodic\n1\n2 1 2\n0\n$EndPeriodic\n",
         {"$Periodic section: cgdem reads unpartitioned meshes without periodic links or data"}},
        {"absurd_v41_entities", replaced(kTet41, "0 0 1 1\n", "0 0 1 100000000\n"), {"$Entities declares"}},
        {"negative_count", replaced(t, "$Nodes\n4\n", "$Nodes\n-4\n"), {"$Nodes header \"-4\" is malformed"}},
        // Cells the solver cannot use.
        {"inverted_cell", replaced(t, "5 4 2 2 1 1 2 3 4", "5 4 2 2 1 2 1 3 4"),
         {"1 inverted or zero-volume cell(s): element 5 (tetrahedron) at (0.25, 0.25, 0.25) volume -1.667e-01 m3"}},
        {"zero_volume_cell", replaced(t, "4 0 0 1", "4 0.3 0.3 0"), {"inverted or zero-volume cell(s): element 5", "volume"}},
        {"nan_coordinate", replaced(t, "3 0 1 0", "3 0 nan 0"), {"node 3 has a non-finite coordinate (0, nan, 0)"}},
        {"inf_coordinate", replaced(t, "2 1 0 0", "2 inf 0 0"), {"node 2 has a non-finite coordinate"}},
        {"second_order_cell", withElements("1", "1 11 2 2 1 1 2 3 4 1 2 3 4 1 2\n"), {"element 1", "gmsh type 11"}},
        {"surface_only", withElements("4", walls), {"2-D mesh: no volume elements"}},
        {"lines_only", withElements("1", "1 1 2 1 1 1 2\n"), {"2-D mesh: no volume elements"}},
        // Boundaries the solver cannot use.
        {"open_boundary", withElements("4", walls.substr(0, walls.rfind("4 2 2")) + "5 4 2 2 1 1 2 3 4\n"),
         {"1 boundary face(s) belong to no physical surface group", "face of element 5 at (0.333333, 0.333333, 0.333333)"}},
        {"non_manifold_face", nonManifold, {"non-manifold face shared by 3 cell sides (elements"}},
        {"disconnected_regions", twoRegions, {"the mesh has 2 disconnected regions", "element 9", "element 10"}},
        {"face_in_two_groups", replaced(replaced(t, "1 2 2 1 1 1 3 2", "1 2 2 3 1 1 3 2\n6 2 2 1 1 1 3 2"), "$Elements\n5\n", "$Elements\n6\n") ,
         {"is in two physical groups"}, kCase + "\n[boundary.group3]\ntype = \"wall\"\n"},
        // Two cells sharing a face whose outer faces carry no physical group.
        {"open_two_cells", twoRegions.substr(0, twoRegions.find("$Elements")) +
                                    "$Elements\n3\n1 2 2 1 1 1 2 3\n2 4 2 2 1 1 2 3 4\n3 4 2 2 1 1 3 2 7\n$EndElements\n",
         {"6 boundary face(s) belong to no physical surface group", "face of element 2 at"}},
    };
}

class BadMeshTest : public ::testing::TestWithParam<BadMesh> {};

TEST_P(BadMeshTest, ExitsOneNamingTheFileAndEntity) {
    const BadMesh& bad = GetParam();
    const fs::path dir = makeCase("mesh_" + bad.name, bad.toml, bad.msh.empty() ? std::string() : bad.msh);
    if (bad.msh.empty()) write(dir / "mesh.msh", "");
    std::vector<std::string> expected = bad.expected;
    expected.insert(expected.begin(), "error: " + (dir / "mesh.msh").string() + ":");
    const Outcome outcome = runCgdem("check " + shellQuote(dir.string()), {.seconds = 30});
    expectRefused(outcome, expected, bad.name);
    // `cgdem mesh` reads the same file without a config: the same refusal.
    const Outcome direct = runCgdem("mesh " + shellQuote((dir / "mesh.msh").string()) + " --out " + shellQuote((dir / "out").string()),
                                    {.seconds = 30});
    if (bad.toml == kCase) expectRefused(direct, expected, bad.name + " (cgdem mesh)");
}

INSTANTIATE_TEST_SUITE_P(Battery, BadMeshTest, ::testing::ValuesIn(badMeshes()),
                         [](const ::testing::TestParamInfo<BadMesh>& info) { return info.param.name; });

} // namespace

TEST(GoodMesh, TheBasesOfTheBatteryPass) {
    for (const auto& [name, msh] : {std::pair{"ascii22", kTetMsh}, std::pair{"binary22", binaryTet()}, std::pair{"ascii41", kTet41}}) {
        const fs::path dir = makeCase(std::string("mesh_good_") + name, kCase, msh);
        const Outcome outcome = runCgdem("check " + shellQuote(dir.string()));
        EXPECT_EQ(outcome.exitCode, 0) << name << ": " << outcome.err;
        EXPECT_THAT(outcome.out, ::testing::HasSubstr("1 cells, 4 faces (0 internal), volume 0.166667 m3")) << name;
    }
}

// Inputs found by tests/fuzz/fuzz_msh, kept as files in tests/input/data.
TEST(FuzzFindings, RefusedBeforeGmshAllocatesForThem) {
    struct Finding {
        const char* name;       // tests/input/data/<name>.msh
        const char* location;   // what follows the file in the message: ":<line>" or ""
        const char* message;
    };
    const Finding findings[] = {
        // Binary 4.1, node block 6 declares 1172926977 nodes: gmsh 4.8 asked for 9.4 GB.
        {"fuzz_v41_binary_block_count", "", "$Nodes block 6 declares 1172926977 entries, more than the 76 left of the 81"},
        // Binary 4.1, surface entity 25 declares 2^41 bounding curves: gmsh 4.8 asked for 8 TB.
        {"fuzz_v41_binary_entity_count", "",
         "$Entities entity 25 declares 2199023255805 bounding entities, more than its data holds"},
        // Binary 4.1, an element names node 2147483715, which does not exist: gmsh 4.8 crashed (SIGSEGV in
        // GModel::getMeshVertexByTag) and cgdem died with exit code 139.
        {"fuzz_v41_binary_undefined_node_segv", "", "element 74 references node 2147483715, which $Nodes does not define"},
        // Binary 2.2, a "$Elements" line inside a broken $MeshFormat: gmsh 4.8 read elements from there and asked
        // for 13 GB.
        {"fuzz_v22_binary_bad_alloc", ":8", "line \"$EndPhysicalNNodes$Nodes\" inside the $MeshFormat section"},
        // Binary 2.2, an element block of gmsh type 60, whose length the pre-check could not know: gmsh 4.8
        // crashed (SIGSEGV in GModel::_readMSH2).
        {"fuzz_v22_binary_unknown_type", "", "binary $Elements block after element 16 has gmsh element type 60"},
    };
    const fs::path data = fs::path(CGDEM_SOURCE_DIR) / "tests/input/data";
    for (const Finding& finding : findings) {
        const fs::path file = data / (std::string(finding.name) + ".msh");
        expectRefused(runCgdem("mesh " + shellQuote(file.string()) + " --out " + shellQuote((cgdem::test::testFolder() / "fuzz_out").string()),
                               {.seconds = 30, .virtualMemoryKiB = 2L << 20}),
                      {"error: " + file.string() + finding.location + ": " + finding.message}, finding.name);
    }
}

TEST(BadMeshFile, MissingFileOrFolderNamedAsMesh) {
    const fs::path dir = makeCase("mesh_missing", kCase, "");
    expectRefused(runCgdem("check " + shellQuote(dir.string())), {(dir / "mesh.msh").string() + ": ", "no such mesh file"},
                  "missing mesh");
    fs::create_directories(dir / "mesh.msh");
    expectRefused(runCgdem("check " + shellQuote(dir.string())), {(dir / "mesh.msh").string() + ": is a folder; expected a .msh or .geo mesh file"},
                  "mesh is a folder");
}
