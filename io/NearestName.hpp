#pragma once
// "did you mean ...?" for misspelled config keys, section names and model names.
#include <optional>
#include <string>
#include <vector>

namespace cgdem::io {

// Optimal string alignment distance (Levenshtein plus adjacent transpositions, so "restitiution" and
// "resitution" are both one or two edits from "restitution").
std::size_t editDistance(const std::string& from, const std::string& to);

// The candidate closest to `word`, if it is close enough to be a plausible typo: at most a third of
// the word's length in edits (at least 1, at most 3), ties going to the earlier candidate; failing that,
// the one candidate the word abbreviates (a prefix or a whole '_'-separated part, words of 3 letters and
// more), none if several do.
std::optional<std::string> nearestName(const std::string& word, const std::vector<std::string>& candidates);

} // namespace cgdem::io
