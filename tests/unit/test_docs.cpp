// The config reference in cases/README.md is the schema's own description: documentation that cannot
// drift from the code. CGDEM_REGENERATE_DOCS=1 rewrites the block instead of failing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "io/ConfigSchema.hpp"

TEST(Docs, CasesReadmeListsEveryConfigKeyAsTheSchemaDescribesIt) {
    const std::string path = std::string(CGDEM_SOURCE_DIR) + "/cases/README.md";
    std::ifstream in(path);
    ASSERT_TRUE(in) << path;
    std::stringstream buffer;
    buffer << in.rdbuf();
    std::string text = buffer.str();
    const std::string begin = "<!-- schema begin -->\n```\n", end = "```\n<!-- schema end -->";
    const auto from = text.find(begin), to = text.find(end);
    ASSERT_NE(from, std::string::npos);
    ASSERT_NE(to, std::string::npos);
    const std::string documented = text.substr(from + begin.size(), to - from - begin.size());
    const std::string schema = cgdem::io::describeSchema();
    if (std::getenv("CGDEM_REGENERATE_DOCS")) {
        text.replace(from + begin.size(), to - from - begin.size(), schema);
        std::ofstream(path) << text;
        return;
    }
    EXPECT_EQ(documented, schema) << "cases/README.md is out of date: run CGDEM_REGENERATE_DOCS=1 build/tests/unit_test_docs";
}
