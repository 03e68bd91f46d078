#include "io/FieldReport.hpp"

#include <fmt/format.h>

namespace cgdem::io {

std::string describeFields(const graph::SimulationState& state) {
    std::string out = state.fields.describe();
    out += "other structures (not fields):\n";
    std::size_t total = 0;
    for (const auto& reporter : state.memory) {
        if (reporter.name == "fields") continue;
        const std::size_t bytes = reporter.bytes();
        out += fmt::format("  {:<34} {:>12} B\n", reporter.name, bytes);
        total += bytes;
    }
    out += fmt::format("  total {} B; with the fields {} B\n", total, total + state.fields.totalBytes());
    return out;
}

} // namespace cgdem::io
