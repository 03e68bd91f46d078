// Gas checkpoint/restart through the command line (DESIGN.md "Output contract": --restart continues
// bitwise identically): the pure-CFD duct case run for 2N steps, and for N steps then restarted from the
// end-of-run checkpoint for N more, must write byte-identical gas snapshots and the same summary figures.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

const fs::path kTmp = fs::path(CGDEM_TEST_TMP);

int runCgdem(const std::string& arguments, std::string& output) {
    const std::string command = "timeout 120 " + std::string(CGDEM_BINARY) + " " + arguments + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return -1;
    std::array<char, 4096> buffer{};
    while (std::fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
    const int status = pclose(pipe);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string slurp(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

} // namespace

TEST(GasRestart, DuctContinuesBitwiseIdentically) {
    fs::create_directories(kTmp);
    const fs::path whole = kTmp / "gas_whole", split = kTmp / "gas_split";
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

    const std::string last = slurp(whole / "gas_000004.vtu");
    ASSERT_FALSE(last.empty()) << "no final snapshot; log:\n" << log;
    EXPECT_EQ(last, slurp(split / "gas_000004.vtu"));
    EXPECT_EQ(slurp(whole / "gas_000003.vtu"), slurp(split / "gas_000003.vtu"));
    EXPECT_EQ(slurp(whole / "case.pvd"), slurp(split / "case.pvd"));
    const auto summary = [](const fs::path& path) { return nlohmann::json::parse(slurp(path)); };
    const auto a = summary(whole / "summary.json"), b = summary(split / "summary.json");
    EXPECT_EQ(a.at("conservation"), b.at("conservation"));
    EXPECT_EQ(a.at("time").at("steps_gas"), b.at("time").at("steps_gas"));
}
