#pragma once
// summary.json, the machine-readable result of a run. Each part of the code
// fills the keys that apply to it by dotted path ("time.steps_gas", "bed.mean_height_m"); the document is
// written atomically. Keys a scene does not produce stay absent; missingContractKeys() tells which.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace cgdem::io {

class SummaryJson {
public:
    SummaryJson() = default;

    // Reads a summary written earlier (study comparisons, tests). Throws InputError naming the file.
    static SummaryJson read(const std::filesystem::path& path);

    // Sets the value at a dotted path, creating the objects on the way: set("mesh.cells", 1200).
    // Throws std::invalid_argument if a prefix of the path already holds a non-object value.
    void set(std::string_view dottedPath, nlohmann::json value);
    // The same with the keys given one by one, for names that contain dots (a pressure tap "p0.5"):
    // set({"pressure", tapName, "mean_pa"}, mean).
    void set(const std::vector<std::string>& keys, nlohmann::json value);

    bool contains(std::string_view dottedPath) const;
    // The value at a dotted path; throws std::out_of_range naming the path if absent.
    const nlohmann::json& at(std::string_view dottedPath) const;

    const nlohmann::json& document() const { return document_; }

    // Writes the document (2-space indented) atomically; throws OutputError. Non-finite doubles become
    // null (JSON has no NaN); health.nan is the flag to read.
    void write(const std::filesystem::path& path) const;

    // The dotted paths required in every summary, in document order. "task_time_s" and
    // "pressure" are maps keyed by node or tap name and are required only to exist.
    static const std::vector<std::string>& contractKeys();
    // The contract keys this document lacks.
    std::vector<std::string> missingContractKeys() const;

private:
    nlohmann::json document_ = nlohmann::json::object();
};

} // namespace cgdem::io
