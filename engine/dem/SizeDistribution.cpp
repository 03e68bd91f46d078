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

SizeDistribution SizeDistribution::logNormal(double diameter, CharacteristicDiameter characteristic,
                                             DistributionBasis basis, double geometricStd, double cutoff) {
    if (!(diameter > 0.0) || !std::isfinite(diameter))
        throw InputError(fmt::format("particles.diameter: expected d > 0, got {}", diameter));
    if (!(geometricStd > 1.0) || !std::isfinite(geometricStd))
        throw InputError(fmt::format("particles.geometric_std: expected σ_g > 1, got {}", geometricStd));
    if (!(cutoff > 0.0) || !std::isfinite(cutoff))
        throw InputError(fmt::format("particles.size_cutoff: expected a cutoff > 0, got {}", cutoff));
    SizeDistribution d;
    d.logStd_ = std::log(geometricStd);
    const double offset = basis == DistributionBasis::Volume ? 3.0 * d.logStd_ : 0.0;
    d.lower_ = -cutoff + offset;
    d.upper_ = cutoff + offset;
    // Every characteristic diameter is d_n times a factor of (s, a, b): the one of unit median fixes d_n.
    d.numberMedian_ = 1.0;
    const double unit = characteristic == CharacteristicDiameter::D32 ? d.sauterDiameter()
                        : basis == DistributionBasis::Number          ? d.medianByNumber()
                                                                      : d.medianByVolume();
    d.numberMedian_ = diameter / unit;
    return d;
}

SizeDistribution SizeDistribution::classes(const std::vector<double>& diameters, const std::vector<double>& fractions,
                                           DistributionBasis basis) {
    if (diameters.empty() || diameters.size() != fractions.size())
        throw InputError(fmt::format("particles.size_class: expected one fraction per diameter and at least one class, "
                                     "got {} diameters and {} fractions", diameters.size(), fractions.size()));
    double total = 0.0;
    for (std::size_t i = 0; i < diameters.size(); ++i) {
        if (!(diameters[i] > 0.0) || !std::isfinite(diameters[i]))
            throw InputError(fmt::format("particles.size_class[{}].diameter: expected d > 0, got {}", i + 1, diameters[i]));
        if (!(fractions[i] >= 0.0) || !std::isfinite(fractions[i]))
            throw InputError(fmt::format("particles.size_class[{}].fraction: expected a fraction >= 0, got {}", i + 1,
                                         fractions[i]));
        for (std::size_t j = 0; j < i; ++j)
            if (diameters[j] == diameters[i])
                throw InputError(fmt::format("particles.size_class[{}].diameter: {} m is also class {}; give each "
                                             "diameter once", i + 1, diameters[i], j + 1));
        total += fractions[i];
    }
    if (std::abs(total - 1.0) > 1e-6)
        throw InputError(fmt::format("particles.size_class: the {} fractions sum to {:.9g}, expected 1", nameOf(basis), total));
    std::vector<std::size_t> order(diameters.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return diameters[a] > diameters[b]; });
    SizeDistribution d;
    double numberTotal = 0.0;
    for (std::size_t i : order) {
        if (fractions[i] == 0.0) continue;
        // A volume (mass) fraction holds f_i / (π d_i³ / 6) particles per unit volume.
        const double number = basis == DistributionBasis::Volume ? fractions[i] / std::pow(diameters[i], 3) : fractions[i];
        d.classDiameters_.push_back(diameters[i]);
        d.classNumberFractions_.push_back(number);
        numberTotal += number;
    }
    for (double& n : d.classNumberFractions_) n /= numberTotal;
    d.numberMedian_ = d.classMedian(0);
    return d;
}

SizeDistribution SizeDistribution::fromParams(const ParticleParams& particles) {
    if (particles.sizeDistribution == SizeDistributionKind::LogNormal)
        return logNormal(particles.diameter, particles.diameterIs, particles.distributionBasis, particles.geometricStd,
                         particles.sizeCutoff);
    if (particles.sizeDistribution == SizeDistributionKind::Classes) {
        std::vector<double> diameters, fractions;
        for (const SizeClassParams& sizeClass : particles.sizeClasses) {
            diameters.push_back(sizeClass.diameter);
            fractions.push_back(sizeClass.fraction);
        }
        return classes(diameters, fractions, particles.distributionBasis);
    }
    return monodisperse(particles.diameter);
}

double SizeDistribution::classMedian(int weightExponent) const {
    // The smallest class at which the weight d^k n, accumulated from the smallest class up, reaches half.
    double total = 0.0;
    for (std::size_t i = 0; i < classDiameters_.size(); ++i)
        total += classNumberFractions_[i] * std::pow(classDiameters_[i], weightExponent);
    double below = 0.0;
    for (std::size_t i = classDiameters_.size(); i-- > 0;) {
        below += classNumberFractions_[i] * std::pow(classDiameters_[i], weightExponent);
        if (below >= 0.5 * total) return classDiameters_[i];
    }
    return classDiameters_.front();
}

double SizeDistribution::smallest() const {
    if (!classDiameters_.empty()) return classDiameters_.back();
    return numberMedian_ * std::exp(logStd_ * lower_);
}
double SizeDistribution::largest() const {
    if (!classDiameters_.empty()) return classDiameters_.front();
    return numberMedian_ * std::exp(logStd_ * upper_);
}

double SizeDistribution::moment(int k) const {
    if (!classDiameters_.empty()) {
        double sum = 0.0;
        for (std::size_t i = 0; i < classDiameters_.size(); ++i)
            sum += classNumberFractions_[i] * std::pow(classDiameters_[i], k);
        return sum;
    }
    if (isMonodisperse()) return std::pow(numberMedian_, k);
    const double s = logStd_;
    return std::pow(numberMedian_, k) * std::exp(0.5 * k * k * s * s) *
           (normalCdf(upper_ - k * s) - normalCdf(lower_ - k * s)) / (normalCdf(upper_) - normalCdf(lower_));
}

double SizeDistribution::medianByNumber() const {
    if (!classDiameters_.empty()) return classMedian(0);
    if (isMonodisperse()) return numberMedian_;
    const double z = normalQuantile(0.5 * (normalCdf(lower_) + normalCdf(upper_)));
    return numberMedian_ * std::exp(logStd_ * z);
}

double SizeDistribution::medianByVolume() const {
    if (!classDiameters_.empty()) return classMedian(3);
    if (isMonodisperse()) return numberMedian_;
    // The volume-weighted density of z is φ(z) e^{3sz} ∝ φ(z − 3s) on [a, b].
    const double shift = 3.0 * logStd_;
    const double z = shift + normalQuantile(0.5 * (normalCdf(lower_ - shift) + normalCdf(upper_ - shift)));
    return numberMedian_ * std::exp(logStd_ * z);
}

std::vector<double> SizeDistribution::sample(std::size_t count, unsigned seed) const {
    std::vector<double> diameters(count, numberMedian_);
    if (!classDiameters_.empty()) {
        // Hamilton's (largest remainder) allotment of the count over the classes; ties go to the larger class.
        const std::size_t classCount = classDiameters_.size();
        std::vector<std::size_t> allotted(classCount);
        std::vector<std::pair<double, std::size_t>> remainders(classCount);
        std::size_t given = 0;
        for (std::size_t i = 0; i < classCount; ++i) {
            const double exact = static_cast<double>(count) * classNumberFractions_[i];
            allotted[i] = static_cast<std::size_t>(std::floor(exact));
            remainders[i] = {exact - static_cast<double>(allotted[i]), i};
            given += allotted[i];
        }
        std::stable_sort(remainders.begin(), remainders.end(),
                         [](const auto& a, const auto& b) { return a.first > b.first; });
        for (std::size_t r = 0; given < count; ++r, ++given) ++allotted[remainders[r % classCount].second];
        std::size_t next = 0;
        for (std::size_t i = 0; i < classCount; ++i)
            for (std::size_t n = 0; n < allotted[i] && next < count; ++n) diameters[next++] = classDiameters_[i];
        return diameters;
    }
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
