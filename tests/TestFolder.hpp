#pragma once
// The scratch folder of the running test.
//
// ctest runs every test of an executable as a process of its own, two at a time under `ctest -j2`, so tests
// of one executable run side by side. A folder per test keeps one from rewriting the case another is
// reading: RunCase's tests once shared one "tiny" case, and a run read a config that a neighbour had just
// truncated (exit 1 in CI, never on a quiet machine). Outside a test body (static initialisation, suite
// set-up) it is the executable's own folder.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace cgdem::test {

inline std::filesystem::path testFolder() {
    std::filesystem::path folder = CGDEM_TEST_TMP;
    if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info()) {
        std::string name = std::string(info->test_suite_name()) + "." + info->name();
        for (char& c : name)
            if (c == '/') c = '_';   // parameterised tests: Suite/Instance.Test/Param
        folder /= name;
    }
    std::filesystem::create_directories(folder);
    return folder;
}

} // namespace cgdem::test
