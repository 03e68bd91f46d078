#pragma once
// The case.pvd time series that ParaView opens as one file: a VTK "Collection" listing, per output time, one
// dataset per part (gas cells, parcels), which ParaView shows as the blocks of one multiblock dataset with
// physical times. The file is rewritten atomically after every addition, so a run killed at any point
// leaves a valid series of the outputs written so far.
#include <filesystem>
#include <string>
#include <vector>

namespace cgdem::io {

struct PvdEntry {
    double time_s = 0.0;
    std::string file;   // relative to the .pvd's folder, '/'-separated
    std::string part;   // e.g. "gas", "parcels"
};

class PvdSeries {
public:
    // Starts a fresh, empty series at `pvdPath` and writes it at once, replacing any case.pvd a previous
    // run left in that folder (its data files are left alone; they are simply no longer listed).
    explicit PvdSeries(std::filesystem::path pvdPath);

    // Continues the series an earlier run wrote (restart). Throws InputError naming the file if it is
    // missing or not a VTK collection.
    static PvdSeries load(const std::filesystem::path& pvdPath);

    // Records `file` (absolute, or relative to the current folder) as part `part` at `time_s` and
    // rewrites the .pvd. Times must not decrease. Throws OutputError if the .pvd cannot be written.
    void add(double time_s, const std::filesystem::path& file, const std::string& part);

    // Drops the entries later than `time_s` and rewrites the .pvd: a restart from a checkpoint at time_s
    // must not keep listing outputs of the abandoned continuation.
    void dropAfter(double time_s);

    const std::vector<PvdEntry>& entries() const { return entries_; }
    const std::filesystem::path& path() const { return pvdPath_; }

private:
    struct Loaded {};
    PvdSeries(std::filesystem::path pvdPath, Loaded);
    void record(double time_s, const std::filesystem::path& file, const std::string& part);
    void write() const;
    int partIndex(const std::string& part) const;

    std::filesystem::path pvdPath_;
    std::vector<PvdEntry> entries_;
    std::vector<std::string> parts_;   // in order of first appearance: ParaView's block index
};

} // namespace cgdem::io
