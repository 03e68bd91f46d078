#pragma once
// Shared pieces of the libFuzzer targets: a per-process scratch folder for the file each input becomes
// (the readers under test take paths, as cgdem does), and the rule every target checks: bad input may
// only ever end in cgdem::InputError. Any other exception is a defect, reported as a crash (abort) so
// that libFuzzer keeps the input.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

namespace cgdem::fuzz {

inline const std::filesystem::path& scratchFolder() {
    static const std::filesystem::path folder = [] {
        const auto path = std::filesystem::temp_directory_path() / ("cgdem_fuzz_" + std::to_string(::getpid()));
        std::filesystem::create_directories(path);
        return path;
    }();
    return folder;
}

inline std::filesystem::path writeInput(const std::string& name, const std::uint8_t* data, std::size_t size) {
    const auto path = scratchFolder() / name;
    std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                 static_cast<std::streamsize>(size));
    return path;
}

[[noreturn]] inline void defect(const char* what, const std::exception* error) {
    std::fprintf(stderr, "cgdem fuzz: %s%s%s\n", what, error ? ": " : "", error ? error->what() : "");
    std::abort();
}

} // namespace cgdem::fuzz
