#pragma once
// Runs the real `cgdem` binary on a bad input the way a user would, under limits that turn the failures
// forbidden on bad input into test failures: a hang (coreutils `timeout`, exit 124), a huge
// allocation (`ulimit -v`, so a bad_alloc or an abort instead of swapping), a crash (a signal: the exit
// code is then 128 + signal, never 1). stdout and stderr are kept apart, because the error line must be
// on stderr.
#include "TestFolder.hpp"
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "CgdemProcess.hpp"

namespace cgdem::inputtest {

namespace fs = std::filesystem;

struct Limits {
    int seconds = 60;                      // wall-clock bound of one run
    long virtualMemoryKiB = 4L << 20;      // 4 GiB: far above a tiny case, far below an absurd count
    long fileSizeKiB = 0;                  // > 0: `ulimit -f`, a file-size limit (EFBIG, like a full disk)
};

struct Outcome {
    int exitCode = -1;        // 0..255 from exit(); 128 + signal when killed
    bool signalled = false;   // killed by a signal (a crash, or the timeout's SIGTERM)
    std::string out, err;
};

using cgdem::test::readWholeFile;

inline void write(const fs::path& path, const std::string& text) {
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

inline std::string shellQuote(const std::string& text) {
    std::string quoted = "'";
    for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

// `arguments` are shell words (quote paths with shellQuote when they may hold spaces).
inline Outcome runCgdem(const std::string& arguments, const Limits& limits = {}) {
    // ctest runs the tests of one file as parallel processes: the stderr file is per process and call.
    static int counter = 0;
    const fs::path errFile = cgdem::test::testFolder() / ("stderr_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".txt");
    // SIGXFSZ is ignored so that a file-size limit makes write() fail with EFBIG instead of killing the
    // process (an ignored signal stays ignored across exec). No core files from a crash.
    std::string script = "ulimit -c 0; ulimit -v " + std::to_string(limits.virtualMemoryKiB) + "; ";
    if (limits.fileSizeKiB > 0) script += "trap '' XFSZ; ulimit -f " + std::to_string(limits.fileSizeKiB) + "; ";
    script += "exec timeout -s KILL " + std::to_string(limits.seconds) + " " +
              shellQuote(CGDEM_BINARY) + " " + arguments;
    const std::string command = "/bin/sh -c " + shellQuote(script) + " 2>" + shellQuote(errFile.string());
    Outcome outcome;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return outcome;
    std::array<char, 4096> buffer{};
    while (std::fgets(buffer.data(), buffer.size(), pipe)) outcome.out += buffer.data();
    const int status = pclose(pipe);
    if (WIFEXITED(status)) {
        outcome.exitCode = WEXITSTATUS(status);
        // sh reports a child killed by signal N as 128 + N; timeout -s KILL reports 137 on a hang.
        outcome.signalled = outcome.exitCode > 128;
    } else {
        outcome.exitCode = 128 + WTERMSIG(status);
        outcome.signalled = true;
    }
    outcome.err = readWholeFile(errFile);
    fs::remove(errFile);
    return outcome;
}

// Exit code 1, nothing but one "error: ..." line on stderr, holding every expected piece. `what` names the
// bad input in failure messages.
// With CGDEM_SHOW_MESSAGES set, every refusal is also printed as "| what | message |" (for reports).
inline void expectRefused(const Outcome& outcome, const std::vector<std::string>& expected, const std::string& what) {
    if (std::getenv("CGDEM_SHOW_MESSAGES")) {
        std::string line = outcome.err.substr(0, outcome.err.find('\n'));
        const std::string tmp = cgdem::test::testFolder().string() + "/";
        for (auto at = line.find(tmp); at != std::string::npos; at = line.find(tmp)) line.erase(at, tmp.size());
        std::printf("| %s | %d | `%s` |\n", what.c_str(), outcome.exitCode, line.c_str());
    }
    EXPECT_FALSE(outcome.signalled) << what << ": killed by a signal or timed out (exit " << outcome.exitCode
                                    << ")\nstderr: " << outcome.err;
    EXPECT_EQ(outcome.exitCode, 1) << what << "\nstderr: " << outcome.err << "\nstdout: " << outcome.out;
    EXPECT_THAT(outcome.err, ::testing::StartsWith("error: ")) << what;
    const auto newline = outcome.err.find('\n');
    EXPECT_EQ(newline, outcome.err.size() - 1) << what << ": expected exactly one line on stderr:\n" << outcome.err;
    for (const std::string& piece : expected) EXPECT_THAT(outcome.err, ::testing::HasSubstr(piece)) << what;
}

// The 1-based line of the first occurrence of `needle` in `text` (0 if absent, which fails the caller's
// expectation).
inline int lineOf(const std::string& text, const std::string& needle) {
    const auto at = text.find(needle);
    if (at == std::string::npos) {
        ADD_FAILURE() << "'" << needle << "' is not in the text";
        return 0;
    }
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

// One tetrahedron whose four faces are the physical surface "walls" (gmsh .msh 2.2 ASCII).
inline const std::string kTetMsh = R"($MeshFormat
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

inline fs::path makeCase(const std::string& name, const std::string& toml, const std::string& msh = kTetMsh) {
    const fs::path dir = cgdem::test::testFolder() / name;
    fs::remove_all(dir);
    write(dir / "case.toml", toml);
    if (!msh.empty()) write(dir / "mesh.msh", msh);
    return dir;
}

} // namespace cgdem::inputtest
