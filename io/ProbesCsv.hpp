#pragma once
// probes.csv: one row per probe sample, "time_s" then the ProbeSampler columns, numbers in their shortest
// round-trip form (they read back to the same doubles). Rows are appended and flushed as they come, so a
// killed run keeps every row written so far (unlike the whole-file outputs this file grows in place; a
// restart rewrites it atomically up to the checkpoint time before appending again).
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

namespace cgdem::io {

class ProbesCsv {
public:
    // Starts a fresh file with the header. Throws OutputError.
    ProbesCsv(std::filesystem::path path, const std::vector<std::string>& columns);
    // Continues the file an earlier run wrote, keeping its rows up to and including time_s (a restart at
    // time_s). Without the file, starts a fresh one. Throws InputError if its header differs from `columns`.
    static ProbesCsv resume(std::filesystem::path path, const std::vector<std::string>& columns, double time_s);

    void append(double time_s, std::span<const double> values);

private:
    ProbesCsv(std::filesystem::path path, const std::string& contents);
    std::filesystem::path path_;
    std::ofstream out_;
};

std::string probesCsvHeader(const std::vector<std::string>& columns);

} // namespace cgdem::io
