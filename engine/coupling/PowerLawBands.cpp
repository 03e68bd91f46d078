#include "engine/coupling/PowerLawBands.hpp"

#include <cmath>

#include <fmt/format.h>

#include "mesh/InputError.hpp"

namespace cgdem::coupling {

namespace {
// Horner in double precision: the last Zhang band cancels to 4-5 digits.
double cubic(const std::array<double, 4>& c, double x) { return ((c[3] * x + c[2]) * x + c[1]) * x + c[0]; }
} // namespace

void PowerLawBands::configure(const CouplingParams& params, const std::filesystem::path&) {
    if (params.emmsBands.empty())
        throw InputError("coupling.emms_band: drag_correction = \"table\" needs [[coupling.emms_band]] entries or emms_file");
    for (std::size_t k = 0; k < params.emmsBands.size(); ++k)
        if (!(params.emmsBands[k].voidageMax > params.emmsBands[k].voidageMin))
            throw InputError(fmt::format("coupling.emms_band[{}]: expected voidage_max > voidage_min", k));
    bands_ = params.emmsBands;
    scale_ = params.emmsScale;
}

double PowerLawBands::raw(double eps, double re) const {
    for (const EmmsBandParams& band : bands_) {
        if (eps < band.voidageMin || eps > band.voidageMax) continue;
        const double a = cubic(band.a, eps), b = cubic(band.b, eps), c = cubic(band.c, eps);
        return a * std::pow(re + b, c) / scale_;
    }
    return 1.0;
}

PowerLawBands zhang2010Bands() {
    std::vector<EmmsBandParams> bands(3);
    bands[0] = {0.65, 0.712, {-0.70, 3.35, -5.36, 2.93}, {107.42, -509.47, 799.18, -414.05}, {3.87, -16.80, 29.54, -17.62}};
    bands[1] = {0.712, 0.976, {0.99, -2.09, 0.08, 1.33}, {25.28, -79.46, 83.31, -29.12}, {0.91, 4.52, -11.89, 6.76}};
    bands[2] = {0.976, 0.998, {22899.63, -69915.92, 71155.28, -24138.87}, {53478.28, -162356.87, 164292.53, -55413.85},
                {-39578.26, 120883.43, -123073.51, 41768.94}};
    return PowerLawBands(std::move(bands), 1.376);
}

namespace {
class Zhang2010 final : public PowerLawBands {
public:
    Zhang2010() : PowerLawBands(zhang2010Bands()) {}
    std::string name() const override { return "zhang2010"; }
    void configure(const CouplingParams&, const std::filesystem::path&) override {}
};
} // namespace

CGDEM_REGISTER_MODEL(EmmsCorrection, Zhang2010, "zhang2010");

} // namespace cgdem::coupling
