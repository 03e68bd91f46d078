#include "io/ProbesCsv.hpp"

#include <charconv>
#include <sstream>

#include <fmt/format.h>

#include "io/AtomicFile.hpp"
#include "mesh/InputError.hpp"

namespace cgdem::io {

std::string probesCsvHeader(const std::vector<std::string>& columns) {
    return fmt::format("time_s{}{}\n", columns.empty() ? "" : ",", fmt::join(columns, ","));
}

ProbesCsv::ProbesCsv(std::filesystem::path path, const std::string& contents) : path_(std::move(path)) {
    writeFileAtomically(path_, contents);
    out_.open(path_, std::ios::app);
    if (!out_) throw OutputError(fmt::format("{}: cannot open for appending", path_.string()));
}

ProbesCsv::ProbesCsv(std::filesystem::path path, const std::vector<std::string>& columns)
    : ProbesCsv(std::move(path), probesCsvHeader(columns)) {}

ProbesCsv ProbesCsv::resume(std::filesystem::path path, const std::vector<std::string>& columns, double time_s) {
    std::ifstream in(path);
    if (!in) return ProbesCsv(std::move(path), columns);
    const std::string header = probesCsvHeader(columns);
    std::string line, kept;
    if (!std::getline(in, line) || line + "\n" != header)
        throw InputError(fmt::format("{}: line 1: expected the header '{}' of this case's probes, found '{}'", path.string(),
                                     header.substr(0, header.size() - 1), line));
    kept = header;
    while (std::getline(in, line)) {
        double time = 0.0;
        const auto comma = line.find(',');
        const std::string first = line.substr(0, comma);
        const auto [end, error] = std::from_chars(first.data(), first.data() + first.size(), time);
        // A partial last line (the run was killed mid-write) or a row after the checkpoint is dropped.
        if (error != std::errc() || end != first.data() + first.size() || time > time_s) break;
        kept += line + "\n";
    }
    return ProbesCsv(std::move(path), kept);
}

void ProbesCsv::append(double time_s, std::span<const double> values) {
    std::string row = fmt::format("{}", time_s);
    for (const double v : values) row += fmt::format(",{}", v);
    row += "\n";
    out_ << row << std::flush;
    if (!out_) throw OutputError(fmt::format("{}: write failed", path_.string()));
}

} // namespace cgdem::io
