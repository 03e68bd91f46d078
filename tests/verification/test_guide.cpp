// cases/GUIDE.md is run as written: every `build/cgdem` command in it succeeds (runs shortened to a few
// steps, output folders moved into the test's own), and the figures it quotes for cases/cylinder are the
// ones `cgdem check` prints.
#include "CgdemProcess.hpp"
#include "TestFolder.hpp"
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace {

std::vector<std::string> guideCommands() {
    const std::string text = cgdem::test::readWholeFile(fs::path(CGDEM_SOURCE_DIR) / "cases" / "GUIDE.md");
    std::vector<std::string> commands;
    std::stringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
        const auto start = line.find("build/cgdem ");
        if (line.rfind("    build/cgdem ", 0) == 0 && start != std::string::npos) commands.push_back(line.substr(start + 12));
    }
    return commands;
}

} // namespace

TEST(Guide, EveryCommandOfTheGuideRunsOnTheCylinder) {
    const std::vector<std::string> commands = guideCommands();
    ASSERT_GE(commands.size(), 3u) << "the guide's commands (indented `build/cgdem ...` lines)";
    const fs::path folder = cgdem::test::testFolder();
    for (std::string command : commands) {
        // Paths are the project root's; outputs go to the test's folder; runs stop after 20 ms.
        command = std::regex_replace(command, std::regex(R"(cases/)"), (fs::path(CGDEM_SOURCE_DIR) / "cases").string() + "/");
        command = std::regex_replace(command, std::regex(R"(--out out/(\S+))"), "--out " + (folder / "$1").string());
        if (command.rfind("run ", 0) == 0) command += " --end 0.02 --out " + (folder / "run").string();
        std::string out;
        EXPECT_EQ(cgdem::test::runCgdem(command, out, 300), 0) << command << "\n" << out;
        if (command.rfind("run ", 0) == 0) EXPECT_THAT(out, HasSubstr("parcels: 8000 inserted, 8000 in the domain")) << out;
        if (command.rfind("mesh ", 0) == 0) EXPECT_THAT(out, HasSubstr("1920 hexahedron")) << out;
    }
}

TEST(Guide, CheckPrintsTheBedFiguresTheGuideQuotes) {
    std::string out;
    ASSERT_EQ(cgdem::test::runCgdem("check " + (fs::path(CGDEM_SOURCE_DIR) / "cases" / "cylinder").string(), out), 0) << out;
    EXPECT_THAT(out, HasSubstr("bed: 8000 parcels (l = 2) representing 64000 primary particles of 0.001 m, 0.08713 kg"));
    EXPECT_THAT(out, HasSubstr("W/A = 446.7 Pa"));
    EXPECT_THAT(out, HasSubstr("= 1.99 U_mf (U_mf 0.5539 m/s"));
    EXPECT_THAT(out, HasSubstr("inlet Courant number 0.0518"));
    EXPECT_THAT(out, HasSubstr("DEM step 1.19048e-05 s (21 per coupling step)"));
}

// `cgdem mesh --size` writes a mesh of another size under its own name, so the mesh.vtu of the case's own
// mesh in the same folder stays what it was.
TEST(Guide, MeshOfAnotherSizeDoesNotReplaceTheCasesMeshVtu) {
    const fs::path folder = cgdem::test::testFolder(), cylinder = fs::path(CGDEM_SOURCE_DIR) / "cases" / "cylinder";
    std::string out;
    ASSERT_EQ(cgdem::test::runCgdem("mesh " + cylinder.string() + " --out " + folder.string(), out), 0) << out;
    const std::string own = cgdem::test::readWholeFile(folder / "mesh.vtu");
    out.clear();
    ASSERT_EQ(cgdem::test::runCgdem("mesh " + cylinder.string() + " --size 0.01 --out " + folder.string(), out), 0) << out;
    EXPECT_THAT(out, HasSubstr("mesh_size_0.01.vtu"));
    EXPECT_GT(fs::file_size(folder / "mesh_size_0.01.vtu"), 1000u);
    EXPECT_EQ(cgdem::test::readWholeFile(folder / "mesh.vtu"), own);
}
