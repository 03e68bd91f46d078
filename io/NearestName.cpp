#include "io/NearestName.hpp"

#include <algorithm>
#include <cctype>

namespace cgdem::io {

std::size_t editDistance(const std::string& from, const std::string& to) {
    const std::size_t rows = from.size() + 1, cols = to.size() + 1;
    std::vector<std::size_t> distance(rows * cols);
    auto at = [&](std::size_t i, std::size_t j) -> std::size_t& { return distance[i * cols + j]; };
    for (std::size_t i = 0; i < rows; ++i) at(i, 0) = i;
    for (std::size_t j = 0; j < cols; ++j) at(0, j) = j;
    for (std::size_t i = 1; i < rows; ++i) {
        for (std::size_t j = 1; j < cols; ++j) {
            const bool same = std::tolower(static_cast<unsigned char>(from[i - 1])) ==
                              std::tolower(static_cast<unsigned char>(to[j - 1]));
            at(i, j) = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, at(i - 1, j - 1) + (same ? 0 : 1)});
            if (i > 1 && j > 1 && from[i - 1] == to[j - 2] && from[i - 2] == to[j - 1])
                at(i, j) = std::min(at(i, j), at(i - 2, j - 2) + 1);
        }
    }
    return at(rows - 1, cols - 1);
}

std::optional<std::string> nearestName(const std::string& word, const std::vector<std::string>& candidates) {
    const std::size_t limit = std::clamp<std::size_t>(word.size() / 3, 1, 3);
    std::optional<std::string> best;
    std::size_t bestDistance = limit + 1;
    for (const auto& candidate : candidates) {
        const std::size_t distance = editDistance(word, candidate);
        if (distance < bestDistance) {
            bestDistance = distance;
            best = candidate;
        }
    }
    if (best || word.size() < 3) return best;
    // A shortened name ("scale" for "scale_factor", "interval" for "vtk_interval"): the one candidate of
    // which the word is a whole '_'-separated part, or a prefix.
    auto abbreviates = [&](const std::string& candidate) {
        std::string lower;
        for (char c : candidate) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        std::string w;
        for (char c : word) w += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (lower.rfind(w, 0) == 0) return true;
        for (std::size_t start = 0; start <= lower.size();) {
            const std::size_t end = std::min(lower.find('_', start), lower.size());
            if (lower.compare(start, end - start, w) == 0) return true;
            start = end + 1;
        }
        return false;
    };
    std::optional<std::string> only;
    for (const auto& candidate : candidates) {
        if (!abbreviates(candidate)) continue;
        if (only) return std::nullopt;   // ambiguous: no guess
        only = candidate;
    }
    return only;
}

} // namespace cgdem::io
