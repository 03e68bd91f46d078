#include "engine/dem/SizeDistribution.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include <fmt/format.h>

#include "mesh/InputError.hpp"

namespace cgdem::dem {

namespace {
double normalCdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

// z with Φ(z) = p, by bisection (monotone, exact to the last bits within 200 halvings of [−40, 40]).
double normalQuantile(double p) {
    double lo = -40.0, hi = 40.0;
    for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
        const double mid = 0.5 * (lo + hi);
        (normalCdf(mid) < p ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}
} // namespace

SizeDistribution SizeDistribution::monodisperse(double diameter) {
    if (!(diameter > 0.0) || !std::isfinite(diameter))
        throw InputError(fmt::format("particles.diameter: expected d > 0, got {}", diameter));
    SizeDistribution d;
    d.numberMedian_ = diameter;
    return d;
}

SizeDistribution SizeDistribution::logNormal(double diameter, const std::string& characteristic,
                                             const std::string& basis, double geometricStd, double cutoff) {
    if (!(diameter > 0.0) || !std::isfinite(diameter))
        throw InputError(fmt::format("particles.diameter: expected d > 0, got {}", diameter));
    if (!(geometricStd > 1.0) || !std::isfinite(geometricStd))
        throw InputError(fmt::format("particles.geometric_std: expected σ_g > 1, got {}", geometricStd));
    if (!(cutoff > 0.0) || !std::isfinite(cutoff))
        throw InputError(fmt::format("particles.size_cutoff: expected a cutoff > 0, got {}", cutoff));
    if (characteristic != "d32" && characteristic != "d50")
        throw InputError(fmt::format("particles.diameter_is = \"{}\": expected \"d32\" or \"d50\"", characteristic));
    if (basis != "number" && basis != "volume")
        throw InputError(fmt::format("particles.distribution_basis = \"{}\": expected \"number\" or \"volume\"", basis));
    SizeDistribution d;
    d.logStd_ = std::log(geometricStd);
    const double offset = basis == "volume" ? 3.0 * d.logStd_ : 0.0;
    d.lower_ = -cutoff + offset;
    d.upper_ = cutoff + offset;
    // Every characteristic diameter is d_n times a factor of (s, a, b): the one of unit median fixes d_n.
    d.numberMedian_ = 1.0;
    const double unit = characteristic == "d32" ? d.sauterDiameter()
                        : basis == "number"     ? d.medianByNumber()
                                                : d.medianByVolume();
    d.numberMedian_ = diameter / unit;
    return d;
}

SizeDistribution SizeDistribution::fromParams(const ParticleParams& particles) {
    if (particles.sizeDistribution == "log_normal")
        return logNormal(particles.diameter, particles.diameterIs, particles.distributionBasis, particles.geometricStd,
                         particles.sizeCutoff);
    if (particles.sizeDistribution != "monodisperse")
        throw InputError(fmt::format("particles.size_distribution = \"{}\": expected \"monodisperse\" or \"log_normal\"",
                                     particles.sizeDistribution));
    return monodisperse(particles.diameter);
}

double SizeDistribution::smallest() const { return numberMedian_ * std::exp(logStd_ * lower_); }
double SizeDistribution::largest() const { return numberMedian_ * std::exp(logStd_ * upper_); }

double SizeDistribution::moment(int k) const {
    if (isMonodisperse()) return std::pow(numberMedian_, k);
    const double s = logStd_;
    return std::pow(numberMedian_, k) * std::exp(0.5 * k * k * s * s) *
           (normalCdf(upper_ - k * s) - normalCdf(lower_ - k * s)) / (normalCdf(upper_) - normalCdf(lower_));
}

double SizeDistribution::medianByNumber() const {
    if (isMonodisperse()) return numberMedian_;
    const double z = normalQuantile(0.5 * (normalCdf(lower_) + normalCdf(upper_)));
    return numberMedian_ * std::exp(logStd_ * z);
}

double SizeDistribution::medianByVolume() const {
    if (isMonodisperse()) return numberMedian_;
    // The volume-weighted density of z is φ(z) e^{3sz} ∝ φ(z − 3s) on [a, b].
    const double shift = 3.0 * logStd_;
    const double z = shift + normalQuantile(0.5 * (normalCdf(lower_ - shift) + normalCdf(upper_ - shift)));
    return numberMedian_ * std::exp(logStd_ * z);
}

std::vector<double> SizeDistribution::sample(std::size_t count, unsigned seed) const {
    std::vector<double> diameters(count, numberMedian_);
    if (isMonodisperse()) return diameters;
    // Inverse-CDF sampling of the truncated normal: one uniform per draw, no rejection loop.
    std::mt19937_64 rng(seed ^ 0x5eed5eedULL);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double from = normalCdf(lower_), to = normalCdf(upper_);
    for (double& d : diameters) d = numberMedian_ * std::exp(logStd_ * normalQuantile(from + unit(rng) * (to - from)));
    std::sort(diameters.begin(), diameters.end(), std::greater<>());
    return diameters;
}

} // namespace cgdem::dem
