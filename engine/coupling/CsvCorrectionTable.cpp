#include "engine/coupling/CsvCorrectionTable.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "engine/coupling/PowerLawBands.hpp"
#include "mesh/InputError.hpp"

namespace cgdem::coupling {

CsvCorrectionTable CsvCorrectionTable::read(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) throw InputError(fmt::format("{}: cannot open the EMMS table (coupling.emms_file)", file.string()));
    std::string line;
    std::getline(in, line);   // header
    int lineNo = 1, columns = 0;
    std::map<std::pair<double, double>, double> points;
    while (std::getline(in, line)) {
        ++lineNo;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::vector<double> row;
        std::stringstream cells(line);
        std::string cell;
        while (std::getline(cells, cell, ',')) {
            try {
                std::size_t used = 0;
                row.push_back(std::stod(cell, &used));
                if (cell.find_first_not_of(" \t\r", used) != std::string::npos) throw std::invalid_argument(cell);
            } catch (const std::exception&) {
                throw InputError(fmt::format("{}:{}: expected a number, got '{}'", file.string(), lineNo, cell));
            }
        }
        if (columns == 0) columns = static_cast<int>(row.size());
        if ((row.size() != 2 && row.size() != 3) || static_cast<int>(row.size()) != columns)
            throw InputError(fmt::format("{}:{}: expected {} columns (voidage[,reynolds],H_d), got {}", file.string(), lineNo,
                                         columns == 3 ? 3 : 2, row.size()));
        if (!std::all_of(row.begin(), row.end(), [](double v) { return std::isfinite(v); }))
            throw InputError(fmt::format("{}:{}: non-finite value", file.string(), lineNo));
        const double re = columns == 3 ? row[1] : 0.0;
        if (!points.emplace(std::make_pair(row[0], re), row.back()).second)
            throw InputError(fmt::format("{}:{}: duplicate point", file.string(), lineNo));
    }
    if (points.empty()) throw InputError(fmt::format("{}: the EMMS table has no rows", file.string()));
    CsvCorrectionTable table;
    for (const auto& [key, v] : points) {
        table.voidages.push_back(key.first);
        if (columns == 3) table.reynolds.push_back(key.second);
    }
    auto unique = [](std::vector<double>& v) {
        std::sort(v.begin(), v.end());
        v.erase(std::unique(v.begin(), v.end()), v.end());
    };
    unique(table.voidages);
    unique(table.reynolds);
    const std::size_t nr = std::max<std::size_t>(1, table.reynolds.size());
    if (points.size() != table.voidages.size() * nr)
        throw InputError(fmt::format("{}: expected a full grid of {} voidages x {} Reynolds numbers, got {} points",
                                     file.string(), table.voidages.size(), nr, points.size()));
    table.values.resize(points.size());
    for (const auto& [key, v] : points) {
        const auto i = std::lower_bound(table.voidages.begin(), table.voidages.end(), key.first) - table.voidages.begin();
        const auto j = columns == 3 ? std::lower_bound(table.reynolds.begin(), table.reynolds.end(), key.second) - table.reynolds.begin() : 0;
        table.values[i * nr + j] = v;
    }
    return table;
}

namespace {
// Index of the interval and weight of its upper end, clipped to the table.
std::pair<std::size_t, double> bracket(const std::vector<double>& axis, double x) {
    if (axis.size() < 2 || x <= axis.front()) return {0, 0.0};
    if (x >= axis.back()) return {axis.size() - 2, 1.0};
    const std::size_t i = std::upper_bound(axis.begin(), axis.end(), x) - axis.begin() - 1;
    return {i, (x - axis[i]) / (axis[i + 1] - axis[i])};
}
} // namespace

double CsvCorrectionTable::value(double eps, double re) const {
    const std::size_t nr = std::max<std::size_t>(1, reynolds.size());
    const auto [i, wi] = bracket(voidages, eps);
    const auto [j, wj] = bracket(reynolds, re);
    auto at = [&](std::size_t a, std::size_t b) {
        return values[std::min(a, voidages.size() - 1) * nr + std::min(b, nr - 1)];
    };
    return (1 - wi) * ((1 - wj) * at(i, j) + wj * at(i, j + 1)) + wi * ((1 - wj) * at(i + 1, j) + wj * at(i + 1, j + 1));
}

namespace {
// drag_correction = "table": power-law bands from [[coupling.emms_band]], or the CSV of emms_file.
class TableCorrection final : public EmmsCorrection {
public:
    std::string name() const override { return "table"; }
    void configure(const CouplingParams& params, const std::filesystem::path& caseDir) override {
        if (!params.emmsFile.empty()) {
            const auto file = params.emmsFile.is_absolute() ? params.emmsFile : caseDir / params.emmsFile;
            csv_ = CsvCorrectionTable::read(file);
            useCsv_ = true;
        } else {
            bands_.configure(params, caseDir);
        }
    }
    double raw(double eps, double re) const override { return useCsv_ ? csv_.value(eps, re) : bands_.raw(eps, re); }

private:
    bool useCsv_ = false;
    CsvCorrectionTable csv_;
    PowerLawBands bands_;
};
} // namespace

CGDEM_REGISTER_MODEL(EmmsCorrection, TableCorrection, "table");

} // namespace cgdem::coupling
