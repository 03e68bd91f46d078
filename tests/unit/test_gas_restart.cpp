// Gas checkpoint/restart through the command line (--restart continues
// bitwise identically): the pure-CFD duct case run for 2N steps, and for N steps then restarted from the
// end-of-run checkpoint for N more, must write byte-identical gas snapshots and the same summary figures.
#include "TestFolder.hpp"
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>
#include "CgdemProcess.hpp"

namespace fs = std::filesystem;

namespace {
using cgdem::test::runCgdem;
using cgdem::test::readWholeFile;


} // namespace

TEST(GasRestart, DuctContinuesBitwiseIdentically) {
    const fs::path whole = cgdem::test::testFolder() / "gas_whole", split = cgdem::test::testFolder() / "gas_split";
    fs::remove_all(whole);
    fs::remove_all(split);
    // 4 mm cells (1250 hexahedra), dt = 5 ms: 8 steps in all, a snapshot every 2 steps.
    const std::string common = std::string(CGDEM_SOURCE_DIR) + "/cases/duct --threads 2 --set mesh.size=0.004 "
                               "--set output.vtk_interval=0.01";
    std::string log;
    ASSERT_EQ(runCgdem("run " + common + " --end 0.04 --out " + whole.string(), log), 0) << log;
    ASSERT_EQ(runCgdem("run " + common + " --end 0.02 --out " + split.string(), log), 0) << log;
    // Without a checkpoint_interval the only checkpoint is the end-of-run one, in the first slot.
    const fs::path checkpoint = split / "checkpoint_a.bin";
    ASSERT_TRUE(fs::exists(checkpoint)) << log;
    ASSERT_EQ(runCgdem("run " + common + " --end 0.04 --out " + split.string() + " --restart " + checkpoint.string(), log), 0)
        << log;

    const std::string last = readWholeFile(whole / "gas_000004.vtu");
    ASSERT_FALSE(last.empty()) << "no final snapshot; log:\n" << log;
    EXPECT_EQ(last, readWholeFile(split / "gas_000004.vtu"));
    EXPECT_EQ(readWholeFile(whole / "gas_000003.vtu"), readWholeFile(split / "gas_000003.vtu"));
    EXPECT_EQ(readWholeFile(whole / "case.pvd"), readWholeFile(split / "case.pvd"));
    const auto summary = [](const fs::path& path) { return nlohmann::json::parse(readWholeFile(path)); };
    const auto a = summary(whole / "summary.json"), b = summary(split / "summary.json");
    EXPECT_EQ(a.at("conservation"), b.at("conservation"));
    EXPECT_EQ(a.at("time").at("steps_gas"), b.at("time").at("steps_gas"));
}

// The same with the realizable k–epsilon model: k, dissipation and the turbulent viscosity the next
// momentum step reads are checkpointed, so the continuation is bitwise identical; the gas snapshots carry
// the three turbulence arrays (and the laminar ones above do not).
TEST(GasRestart, TurbulentDuctContinuesBitwiseIdentically) {
    const fs::path whole = cgdem::test::testFolder() / "turbulent_whole", split = cgdem::test::testFolder() / "turbulent_split";
    fs::remove_all(whole);
    fs::remove_all(split);
    // 1 m/s in the 20 mm duct: Re = 1300; inlet intensity 10 % and l = 1.4 mm give mu_t = 6 mu at the inlet.
    const std::string common = std::string(CGDEM_SOURCE_DIR) + "/cases/duct --threads 2 --set mesh.size=0.004 "
                               "--set output.vtk_interval=0.002 --set gas.dt=0.001 --set boundary.inlet.normal_velocity=1.0 "
                               "--set gas.turbulence=realizable_k_epsilon --set gas.turbulence_intensity=0.1 "
                               "--set gas.turbulence_length_scale=0.0014";
    std::string log;
    ASSERT_EQ(runCgdem("run " + common + " --end 0.008 --out " + whole.string(), log), 0) << log;
    ASSERT_EQ(runCgdem("run " + common + " --end 0.004 --out " + split.string(), log), 0) << log;
    const fs::path checkpoint = split / "checkpoint_a.bin";
    ASSERT_TRUE(fs::exists(checkpoint)) << log;
    ASSERT_EQ(runCgdem("run " + common + " --end 0.008 --out " + split.string() + " --restart " + checkpoint.string(), log), 0)
        << log;
    const std::string last = readWholeFile(whole / "gas_000004.vtu");
    ASSERT_FALSE(last.empty()) << "no final snapshot; log:\n" << log;
    EXPECT_EQ(last, readWholeFile(split / "gas_000004.vtu"));
    EXPECT_EQ(readWholeFile(whole / "gas_000003.vtu"), readWholeFile(split / "gas_000003.vtu"));
    for (const char* array : {"Name=\"k\"", "Name=\"dissipation\"", "Name=\"turbulent_viscosity\""})
        EXPECT_NE(last.find(array), std::string::npos) << array;
    const auto summary = [](const fs::path& path) { return nlohmann::json::parse(readWholeFile(path)); };
    const auto a = summary(whole / "summary.json"), b = summary(split / "summary.json");
    EXPECT_EQ(a.at("conservation"), b.at("conservation"));
    EXPECT_EQ(a.at("time").at("steps_gas"), b.at("time").at("steps_gas"));
}

TEST(GasRestart, TurbulentDuctDoesNotDependOnTheThreadCount) {
    const std::string common = std::string(CGDEM_SOURCE_DIR) + "/cases/duct --set mesh.size=0.004 "
                               "--set output.vtk_interval=0.002 --set gas.dt=0.001 --set boundary.inlet.normal_velocity=1.0 "
                               "--set gas.turbulence=realizable_k_epsilon --end 0.004";
    std::string log;
    for (int threads : {1, 2}) {
        const fs::path out = cgdem::test::testFolder() / ("turbulent_threads" + std::to_string(threads));
        fs::remove_all(out);
        ASSERT_EQ(runCgdem("run " + common + " --threads " + std::to_string(threads) + " --out " + out.string(), log), 0) << log;
    }
    const std::string one = readWholeFile(cgdem::test::testFolder() / "turbulent_threads1" / "gas_000002.vtu");
    ASSERT_FALSE(one.empty()) << log;
    EXPECT_NE(one.find("Name=\"turbulent_viscosity\""), std::string::npos);
    EXPECT_EQ(one, readWholeFile(cgdem::test::testFolder() / "turbulent_threads2" / "gas_000002.vtu"));
}

TEST(GasRestart, LaminarSnapshotsCarryNoTurbulenceArrays) {
    const fs::path out = cgdem::test::testFolder() / "laminar_only";
    fs::remove_all(out);
    std::string log;
    ASSERT_EQ(runCgdem("run " + std::string(CGDEM_SOURCE_DIR) + "/cases/duct --set mesh.size=0.004 --set output.vtk_interval=0.005 "
                       "--end 0.005 --out " + out.string(), log), 0) << log;
    const std::string text = readWholeFile(out / "gas_000001.vtu");
    ASSERT_FALSE(text.empty()) << log;
    EXPECT_NE(text.find("Name=\"pressure\""), std::string::npos);
    for (const char* array : {"Name=\"k\"", "Name=\"dissipation\"", "Name=\"turbulent_viscosity\""})
        EXPECT_EQ(text.find(array), std::string::npos) << array;
}
