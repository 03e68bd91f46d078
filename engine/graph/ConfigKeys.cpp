#include "engine/graph/ConfigKeys.hpp"

#include <stdexcept>

namespace cgdem::config {

SectionRegistry& SectionRegistry::instance() {
    static SectionRegistry registry;   // function-local: safe against static-initialisation order
    return registry;
}

void SectionRegistry::add(SectionSchema section, std::string effect) {
    for (const SectionSchema& existing : sections_)
        if (existing.path == section.path) throw std::logic_error("config section registered twice: " + section.path);
    sections_.push_back(std::move(section));
    effects_.push_back(std::move(effect));
}

const std::string& SectionRegistry::effectOf(const std::string& path) const {
    static const std::string none;
    for (std::size_t k = 0; k < sections_.size(); ++k)
        if (sections_[k].path == path) return effects_[k];
    return none;
}

} // namespace cgdem::config
