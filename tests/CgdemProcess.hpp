#pragma once
// Test helpers shared by every test family: run the real `cgdem` binary as a user does and read a file
// whole (for byte-for-byte comparisons of outputs and checkpoints). The bad-input battery has its own
// runner with memory and time limits (tests/input/CliRun.hpp).
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace cgdem::test {

// Runs `cgdem <arguments>` with stderr joined to stdout into `output`; the exit code, or 128 + signal
// (SIGTERM = 143 when it ran longer than `timeoutSeconds`: a hang, not a slow machine, should end it).
inline int runCgdem(const std::string& arguments, std::string& output, int timeoutSeconds = 120) {
    const std::string command = "timeout " + std::to_string(timeoutSeconds) + " " + std::string(CGDEM_BINARY) + " " + arguments + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return -1;
    std::array<char, 4096> buffer{};
    while (std::fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
    const int status = pclose(pipe);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline std::string readWholeFile(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

} // namespace cgdem::test
