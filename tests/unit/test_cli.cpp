// The command line on bad input: every case exits 1 with one error line that names the file (and line),
// key or mesh entity — never a crash, a hang or a silent success.
#include "TestFolder.hpp"
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

using ::testing::HasSubstr;

namespace {


struct Outcome {
    int exitCode = -1;
    std::string output;
};

Outcome runCgdem(const std::string& arguments) {
    // `timeout` turns a hang into a failure (exit 124) instead of a stuck suite.
    const std::string command = "timeout 120 " + std::string(CGDEM_BINARY) + " " + arguments + " 2>&1";
    Outcome outcome;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return outcome;
    std::array<char, 4096> buffer{};
    while (std::fgets(buffer.data(), buffer.size(), pipe)) outcome.output += buffer.data();
    const int status = pclose(pipe);
    outcome.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return outcome;
}

void write(const std::filesystem::path& path, const std::string& text) {
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << text;
}

// One tetrahedron whose four faces are the physical surface "walls".
const char* kTetMsh = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
2
2 1 "walls"
3 2 "fluid"
$EndPhysicalNames
$Nodes
4
1 0 0 0
2 1 0 0
3 0 1 0
4 0 0 1
$EndNodes
$Elements
5
1 2 2 1 1 1 3 2
2 2 2 1 1 1 2 4
3 2 2 1 1 1 4 3
4 2 2 1 1 2 3 4
5 4 2 2 1 1 2 3 4
$EndElements
)";

const char* kCaseToml = R"([mesh]
file = "mesh.msh"

[boundary.walls]
type = "wall"
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

std::filesystem::path makeCase(const std::string& name, const std::string& toml, const std::string& msh) {
    const auto dir = cgdem::test::testFolder() / name;
    std::filesystem::remove_all(dir);
    write(dir / "case.toml", toml);
    if (!msh.empty()) write(dir / "mesh.msh", msh);
    return dir;
}

struct BadCase {
    std::string name;
    std::string toml;
    std::string msh;
    std::string expected;   // the message must contain this
};

std::vector<BadCase> badMeshes() {
    const std::string tet = kTetMsh;
    std::string truncated = tet.substr(0, tet.find("3 0 1 0"));
    std::string garbage(600, '\0');
    for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<char>((i * 7919) % 256);
    return {
        {"version", kCaseToml, replaced(tet, "2.2 0 8", "3.0 0 8"), "mesh.msh: unsupported .msh version 3.0"},
        {"truncated_nodes", kCaseToml, truncated, "mesh.msh"},
        {"truncated_elements", kCaseToml, tet.substr(0, tet.find("5 4 2")), "mesh.msh"},
        {"absurd_count", kCaseToml, replaced(tet, "$Nodes\n4\n", "$Nodes\n1000000000000000\n"), "mesh.msh"},
        {"empty", kCaseToml, std::string(" "), "mesh.msh"},
        {"garbage", kCaseToml, garbage, "mesh.msh"},
        {"undefined_node", kCaseToml, replaced(tet, "5 4 2 2 1 1 2 3 4", "5 4 2 2 1 1 2 3 9"), "mesh.msh"},
        {"nan_coordinate", kCaseToml, replaced(tet, "3 0 1 0", "3 0 nan 0"), "mesh.msh"},
        {"only_2d", kCaseToml, replaced(replaced(tet, "5\n1 2 2", "4\n1 2 2"), "5 4 2 2 1 1 2 3 4\n", ""), "2-D mesh"},
        {"inverted", kCaseToml, replaced(tet, "5 4 2 2 1 1 2 3 4", "5 4 2 2 1 2 1 3 4"), "inverted or zero-volume cell(s): element 5"},
        {"open_boundary", kCaseToml, replaced(replaced(tet, "5\n1 2 2", "4\n1 2 2"), "4 2 2 1 1 2 3 4\n", ""),
         "1 boundary face(s) belong to no physical surface group"},
        {"missing_group_bc", replaced(kCaseToml, "[boundary.walls]\ntype = \"wall\"\n", "[boundary.side]\ntype = \"wall\"\n"), tet,
         "case.toml:4: [boundary.side] names no physical surface group of mesh.msh"},
        {"group_without_bc", std::string("[mesh]\nfile = \"mesh.msh\"\n"), tet, "mesh group 'walls' of mesh.msh (4 faces) has no boundary condition"},
        {"missing_mesh_file", kCaseToml, std::string(), "mesh.msh"},
    };
}

std::vector<BadCase> badConfigs() {
    const std::string tet = kTetMsh;
    const std::string base = std::string(kCaseToml) + "\n[particles]\ndensity = 2500\ndiameter = 0.001\ncount = 10\nfill = \"box [0,0,0] [0.1,0.1,0.1]\"\n";
    return {
        {"misspelled", replaced(base, "density = 2500", "densty = 2500"), tet, "case.toml:8: "},
        {"unknown_section", base + "[partcles]\nseed = 1\n", tet, "case.toml:12"},
        {"duplicate", base + "density = 2400\n", tet, "case.toml:12"},
        {"wrong_type", replaced(base, "density = 2500", "density = \"heavy\""), tet, "case.toml:8"},
        {"restitution_above_one", base + "restitution = 1.2\n", tet, "case.toml:12"},
        {"poisson_half", base + "poisson_ratio = 0.5\n", tet, "case.toml:12"},
        {"negative_density", replaced(base, "density = 2500", "density = -1"), tet, "case.toml:8"},
        {"zero_diameter", replaced(base, "diameter = 0.001", "diameter = 0"), tet, "case.toml:9"},
        {"scale_below_one", base + "[coarse_graining]\nscale_factor = 0.5\n", tet, "case.toml:13"},
        {"unknown_contact", base + "contact = \"hooke\"\n", tet, "case.toml:12"},
        {"missing_required", replaced(base, "fill = \"box [0,0,0] [0.1,0.1,0.1]\"\n", ""), tet, "fill"},
        {"binary_file", std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10), tet, "case.toml"},
        {"truncated_file", base.substr(0, base.size() - 20), tet, "case.toml"},
        {"empty_file", std::string(), tet, "case.toml"},
        {"bad_boundary_type", replaced(base, "type = \"wall\"", "type = \"door\""), tet, "case.toml:5"},
    };
}

} // namespace

TEST(CommandLine, BadMeshesExitOneNamingTheFileAndEntity) {
    for (const BadCase& bad : badMeshes()) {
        const auto dir = makeCase("mesh_" + bad.name, bad.toml, bad.msh);
        const Outcome outcome = runCgdem("check " + dir.string());
        EXPECT_EQ(outcome.exitCode, 1) << bad.name << ": " << outcome.output;
        EXPECT_THAT(outcome.output, HasSubstr(bad.expected)) << bad.name;
        EXPECT_THAT(outcome.output, ::testing::StartsWith("error: ")) << bad.name;
    }
}

TEST(CommandLine, BadConfigsExitOneNamingTheFileAndLine) {
    for (const BadCase& bad : badConfigs()) {
        const auto dir = makeCase("config_" + bad.name, bad.toml, bad.msh);
        const Outcome outcome = runCgdem("check " + dir.string());
        EXPECT_EQ(outcome.exitCode, 1) << bad.name << ": " << outcome.output;
        EXPECT_THAT(outcome.output, HasSubstr(bad.expected)) << bad.name << ": " << outcome.output;
    }
    const auto dir = makeCase("config_bad_set", kCaseToml, kTetMsh);
    const Outcome unknownOverride = runCgdem("check " + dir.string() + " --set particles.densty=3");
    EXPECT_EQ(unknownOverride.exitCode, 1);
    EXPECT_THAT(unknownOverride.output, HasSubstr("--set particles.densty"));
}

TEST(CommandLine, UsageErrorsExitOne) {
    EXPECT_EQ(runCgdem("").exitCode, 1);
    EXPECT_EQ(runCgdem("fly cases/demo").exitCode, 1);
    EXPECT_EQ(runCgdem("check").exitCode, 1);
    EXPECT_EQ(runCgdem("--help").exitCode, 0);
}

TEST(CommandLine, MeshCommandReportsAndWritesVtu) {
    const auto dir = makeCase("mesh_ok", kCaseToml, kTetMsh);
    const Outcome outcome = runCgdem("mesh " + dir.string() + " --json --out " + (dir / "out").string());
    ASSERT_EQ(outcome.exitCode, 0) << outcome.output;
    EXPECT_THAT(outcome.output, HasSubstr("\"cells\": 1"));
    EXPECT_THAT(outcome.output, HasSubstr("\"volume_m3\": 0.16666666666666"));
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / "mesh.vtu"));
}
