#pragma once
// Tabulated EMMS correction: H_d(ε) or H_d(ε, Re_i) from a CSV file, linear (bilinear) interpolation, coordinates
// clipped to the table's range. Format: a header line, then rows "voidage,H_d" (1-D) or
// "voidage,reynolds,H_d" on a full rectangular grid (any row order).
#include <filesystem>
#include <vector>

#include "engine/coupling/EmmsCorrection.hpp"

namespace cgdem::coupling {

class CsvCorrectionTable {
public:
    // InputError "<file>:<line>: ..." on malformed content.
    static CsvCorrectionTable read(const std::filesystem::path& file);
    double value(double voidage, double interstitialReynolds) const;

    std::vector<double> voidages, reynolds;   // ascending; reynolds empty for a 1-D table
    std::vector<double> values;               // voidages.size() x max(1, reynolds.size()), row-major
};

} // namespace cgdem::coupling
