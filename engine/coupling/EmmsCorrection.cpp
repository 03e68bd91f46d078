#include "engine/coupling/EmmsCorrection.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace cgdem::coupling {

double EmmsCorrection::correction(double voidage, double interstitialReynolds) const {
    const double h = raw(voidage, interstitialReynolds);
    if (!(h > kMinimumCorrection)) return kMinimumCorrection;   // also catches NaN
    return std::min(h, 1.0);
}

std::unique_ptr<EmmsCorrection> makeEmmsCorrection(const CouplingParams& params, const std::filesystem::path& caseDir) {
    if (!params.dragCorrection) throw std::logic_error("makeEmmsCorrection: coupling.drag_correction is \"none\"");
    auto model = EmmsRegistry::instance().create(*params.dragCorrection, "coupling.drag_correction");
    model->configure(params, caseDir);
    return model;
}

std::string correctionTableCsv(const EmmsCorrection& correction) {
    const double reynolds[] = {0.0, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0};
    std::string out = "voidage";
    for (double re : reynolds) out += fmt::format(",Re={:g}", re);
    out += '\n';
    for (int k = 0; k <= 100; ++k) {
        const double eps = std::round((0.4 + 0.006 * k) * 1e4) / 1e4;   // exactly the printed value
        out += fmt::format("{:.4f}", eps);
        for (double re : reynolds) out += fmt::format(",{:.6g}", correction.correction(eps, re));
        out += '\n';
    }
    return out;
}

} // namespace cgdem::coupling
