#include "io/SummaryJson.hpp"

#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "io/AtomicFile.hpp"
#include "mesh/InputError.hpp"

namespace cgdem::io {

namespace {

std::vector<std::string> splitDotted(std::string_view dottedPath) {
    std::vector<std::string> keys;
    std::size_t start = 0;
    while (true) {
        const std::size_t dot = dottedPath.find('.', start);
        keys.emplace_back(dottedPath.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
        if (dot == std::string_view::npos) break;
        start = dot + 1;
    }
    for (const std::string& key : keys)
        if (key.empty()) throw std::invalid_argument(fmt::format("summary.json: empty key in path '{}'", dottedPath));
    return keys;
}

// The json_pointer escapes '/' and '~' in keys, so any key text is safe.
nlohmann::json::json_pointer pointerTo(const std::vector<std::string>& keys) {
    nlohmann::json::json_pointer pointer;
    for (const std::string& key : keys) pointer /= key;
    return pointer;
}

std::string joined(const std::vector<std::string>& keys) {
    return fmt::format("{}", fmt::join(keys, "."));
}

} // namespace

SummaryJson SummaryJson::read(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in) throw InputError(fmt::format("{}: cannot open (expected a summary.json)", path.string()));
    SummaryJson summary;
    try {
        summary.document_ = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& error) {
        throw InputError(fmt::format("{}: byte {}: not valid JSON: {}", path.string(), error.byte, error.what()));
    }
    if (!summary.document_.is_object())
        throw InputError(fmt::format("{}: expected a JSON object at the top level", path.string()));
    return summary;
}

void SummaryJson::set(std::string_view dottedPath, nlohmann::json value) { set(splitDotted(dottedPath), std::move(value)); }

void SummaryJson::set(const std::vector<std::string>& keys, nlohmann::json value) {
    if (keys.empty()) throw std::invalid_argument("summary.json: empty key path");
    nlohmann::json* node = &document_;
    for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
        nlohmann::json& child = (*node)[keys[k]];
        if (child.is_null()) child = nlohmann::json::object();
        if (!child.is_object())
            throw std::invalid_argument(fmt::format("summary.json: cannot set '{}': '{}' already holds a {}", joined(keys),
                                                    joined(std::vector<std::string>(keys.begin(), keys.begin() + static_cast<long>(k) + 1)),
                                                    child.type_name()));
        node = &child;
    }
    (*node)[keys.back()] = std::move(value);
}

bool SummaryJson::contains(std::string_view dottedPath) const { return document_.contains(pointerTo(splitDotted(dottedPath))); }

const nlohmann::json& SummaryJson::at(std::string_view dottedPath) const {
    const auto pointer = pointerTo(splitDotted(dottedPath));
    if (!document_.contains(pointer)) throw std::out_of_range(fmt::format("summary.json: no key '{}'", dottedPath));
    return document_.at(pointer);
}

void SummaryJson::write(const std::filesystem::path& path) const {
    // Replace invalid UTF-8 (a case name from the command line) rather than fail at the end of a long run.
    writeFileAtomically(path, document_.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

const std::vector<std::string>& SummaryJson::contractKeys() {
    static const std::vector<std::string> keys{
        "case", "threads", "wall_time_s",
        "mesh.cells", "mesh.faces", "mesh.volume_m3",
        "parcels", "particles_represented", "scale_factor",
        "time.end_s", "time.steps_gas", "time.steps_dem", "time.dt_gas_s", "time.dt_dem_s",
        "task_time_s",
        "bed.mean_height_m", "bed.rms_height_m", "bed.window_s",
        "pressure",
        "voidage_profile.z_m", "voidage_profile.voidage",
        "conservation.parcels_lost", "conservation.gas_mass_imbalance_rel",
        "health.nan", "health.max_overlap_rel", "health.min_voidage"};
    return keys;
}

std::vector<std::string> SummaryJson::missingContractKeys() const {
    std::vector<std::string> missing;
    for (const std::string& key : contractKeys())
        if (!contains(key)) missing.push_back(key);
    return missing;
}

} // namespace cgdem::io
