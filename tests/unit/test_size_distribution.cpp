// The truncated log-normal primary size distribution (engine/dem/SizeDistribution.hpp) against the
// Hatch–Choate relations of the log-normal (Hatch & Choate 1929) and against its own samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "engine/dem/SizeDistribution.hpp"
#include "mesh/InputError.hpp"

using namespace cgdem;
using namespace cgdem::dem;

namespace {
double sampleSauter(const std::vector<double>& d) {
    double cubes = 0.0, squares = 0.0;
    for (double x : d) { cubes += x * x * x; squares += x * x; }
    return cubes / squares;
}

// The diameter below which `weight`-weighted half of the sample lies (weight 0 = by number, 3 = by volume).
double sampleMedian(std::vector<double> d, int weight) {
    std::sort(d.begin(), d.end());
    double total = 0.0;
    for (double x : d) total += std::pow(x, weight);
    double running = 0.0;
    for (double x : d) {
        running += std::pow(x, weight);
        if (running >= 0.5 * total) return x;
    }
    return d.back();
}

double normalPdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi); }
} // namespace

TEST(SizeDistribution, UntruncatedMomentsFollowHatchChoate) {
    const double sigmaG = 1.6, s = std::log(sigmaG);
    // A cutoff of 10 standard deviations leaves the moments up to k = 3 untouched to far below 1e-9.
    const SizeDistribution number = SizeDistribution::logNormal(64e-6, CharacteristicDiameter::D50, DistributionBasis::Number, sigmaG, 10.0);
    EXPECT_NEAR(number.numberMedian(), 64e-6, 1e-18);
    EXPECT_NEAR(number.sauterDiameter() / number.numberMedian(), std::exp(2.5 * s * s), 1e-9);
    EXPECT_NEAR(number.medianByVolume() / number.numberMedian(), std::exp(3.0 * s * s), 1e-9);
    const SizeDistribution volume = SizeDistribution::logNormal(64e-6, CharacteristicDiameter::D50, DistributionBasis::Volume, sigmaG, 10.0);
    EXPECT_NEAR(volume.medianByVolume(), 64e-6, 1e-15);
    EXPECT_NEAR(volume.numberMedian(), 64e-6 * std::exp(-3.0 * s * s), 1e-15);
}

TEST(SizeDistribution, TheGivenDiameterIsThatOfTheTruncatedDistribution) {
    for (const DistributionBasis basisValue : {DistributionBasis::Number, DistributionBasis::Volume}) {
        const std::string_view basis = nameOf(basisValue);
        const SizeDistribution d32 = SizeDistribution::logNormal(64e-6, CharacteristicDiameter::D32, basisValue, 1.8, 2.0);
        EXPECT_NEAR(d32.sauterDiameter(), 64e-6, 1e-17) << basis;
        const SizeDistribution d50 = SizeDistribution::logNormal(64e-6, CharacteristicDiameter::D50, basisValue, 1.8, 2.0);
        EXPECT_NEAR(basisValue == DistributionBasis::Number ? d50.medianByNumber() : d50.medianByVolume(), 64e-6, 1e-15) << basis;
        // The truncation brackets the median of its basis symmetrically in ln d.
        const double median = basisValue == DistributionBasis::Number ? d50.numberMedian() : d50.numberMedian() * std::exp(3.0 * std::pow(std::log(1.8), 2));
        EXPECT_NEAR(std::log(d50.largest() / median), 2.0 * std::log(1.8), 1e-12) << basis;
        EXPECT_NEAR(std::log(median / d50.smallest()), 2.0 * std::log(1.8), 1e-12) << basis;
    }
}

TEST(SizeDistribution, SamplesReproduceTheDistribution) {
    const double sigmaG = 1.5, s = std::log(sigmaG), cutoff = 3.0;
    const SizeDistribution dist = SizeDistribution::logNormal(64e-6, CharacteristicDiameter::D32, DistributionBasis::Volume, sigmaG, cutoff);
    const std::vector<double> d = dist.sample(200000, 7);
    ASSERT_EQ(d.size(), 200000u);
    EXPECT_TRUE(std::is_sorted(d.begin(), d.end(), std::greater<>())) << "largest first";
    EXPECT_GE(d.back(), dist.smallest());
    EXPECT_LE(d.front(), dist.largest());
    // The sample d32 scatters as the mean of d³ does, relative standard error sqrt((E[d⁶]/E[d³]² − 1)/N) (the
    // heavy volume tail; about 0.4 % here): four of those.
    const double standardError = std::sqrt((dist.moment(6) / std::pow(dist.moment(3), 2) - 1.0) / d.size());
    EXPECT_NEAR(sampleSauter(d) / 64e-6, 1.0, 4.0 * standardError);
    EXPECT_NEAR(sampleMedian(d, 3) / dist.medianByVolume(), 1.0, 0.01);
    EXPECT_NEAR(sampleMedian(d, 0) / dist.medianByNumber(), 1.0, 0.01);
    // The standard deviation of ln d against that of the normal truncated to [a, b] (in units of s).
    const double a = -cutoff + 3.0 * s, b = cutoff + 3.0 * s;
    const double mass = 0.5 * (std::erf(b / std::numbers::sqrt2) - std::erf(a / std::numbers::sqrt2));
    const double mean = (normalPdf(a) - normalPdf(b)) / mass;
    const double variance = 1.0 + (a * normalPdf(a) - b * normalPdf(b)) / mass - mean * mean;
    std::vector<double> logs(d.size());
    std::transform(d.begin(), d.end(), logs.begin(), [&](double x) { return std::log(x / dist.numberMedian()) / s; });
    const double sampleMean = std::accumulate(logs.begin(), logs.end(), 0.0) / logs.size();
    double squares = 0.0;
    for (double z : logs) squares += (z - sampleMean) * (z - sampleMean);
    EXPECT_NEAR(sampleMean, mean, 0.01);
    EXPECT_NEAR(std::sqrt(squares / logs.size()), std::sqrt(variance), 0.01);
    std::printf("sigma_g 1.5, d32 64 um by volume: d_n %.3f um, range %.2f-%.2f um, sample d32 %.3f um, z mean %.4f "
                "(%.4f), z std %.4f (%.4f)\n",
                dist.numberMedian() * 1e6, dist.smallest() * 1e6, dist.largest() * 1e6, sampleSauter(d) * 1e6,
                sampleMean, mean, std::sqrt(squares / logs.size()), std::sqrt(variance));
    EXPECT_EQ(d, dist.sample(200000, 7)) << "deterministic for a seed";
}

TEST(SizeDistribution, MonodisperseIsOneDiameter) {
    const SizeDistribution mono = SizeDistribution::monodisperse(1.52e-3);
    EXPECT_TRUE(mono.isMonodisperse());
    EXPECT_EQ(mono.smallest(), 1.52e-3);
    EXPECT_EQ(mono.largest(), 1.52e-3);
    EXPECT_DOUBLE_EQ(mono.sauterDiameter(), 1.52e-3);
    for (double x : mono.sample(10, 1)) EXPECT_EQ(x, 1.52e-3);
}

TEST(SizeDistribution, RefusesAGeometricStdOfOneOrLessNamingTheKey) {
    try {
        (void)SizeDistribution::logNormal(64e-6, CharacteristicDiameter::D32, DistributionBasis::Volume, 1.0, 3.0);
        FAIL() << "expected an InputError";
    } catch (const InputError& error) {
        EXPECT_NE(std::string(error.what()).find("particles.geometric_std"), std::string::npos) << error.what();
    }
    // "d10" is no characteristic diameter: not in the name table the config reader parses by (the schema refuses it).
    EXPECT_FALSE(choiceOf<CharacteristicDiameter>("d10").has_value());
}

TEST(SizeDistribution, SizeClassesByVolumeAreAllottedToTheirMassFractions) {
    // Sieve fractions by mass of 1.0, 1.5 and 2.0 mm; number fractions n_i ∝ f_i / d_i³.
    const std::vector<double> diameters{1.5e-3, 1.0e-3, 2.0e-3}, fractions{0.5, 0.2, 0.3};
    const SizeDistribution table = SizeDistribution::classes(diameters, fractions, DistributionBasis::Volume);
    EXPECT_FALSE(table.isMonodisperse());
    EXPECT_EQ(table.smallest(), 1.0e-3);
    EXPECT_EQ(table.largest(), 2.0e-3);
    double numberTotal = 0.0;
    for (std::size_t i = 0; i < 3; ++i) numberTotal += fractions[i] / std::pow(diameters[i], 3);
    EXPECT_NEAR(table.moment(3) * numberTotal, 1.0, 1e-12);   // E[d³] = Σ n_i d_i³ = 1 / Σ (f_i / d_i³)
    EXPECT_NEAR(table.sauterDiameter(), 1.0 / (0.2 / 1.0e-3 + 0.5 / 1.5e-3 + 0.3 / 2.0e-3), 1e-15);
    EXPECT_EQ(table.medianByVolume(), 1.5e-3);   // 0.2 below it, 0.7 up to it
    EXPECT_EQ(table.medianByNumber(), 1.0e-3);   // the small class holds 200 / 363 of the number
    for (const std::size_t count : {1u, 7u, 1000u, 41063u}) {
        const std::vector<double> d = table.sample(count, 3);
        ASSERT_EQ(d.size(), count);
        EXPECT_TRUE(std::is_sorted(d.begin(), d.end(), std::greater<>()));
        // Every class gets its exact share N n_i to within one parcel.
        for (std::size_t i = 0; i < 3; ++i) {
            const double exact = count * fractions[i] / std::pow(diameters[i], 3) / numberTotal;
            const auto got = static_cast<double>(std::count(d.begin(), d.end(), diameters[i]));
            EXPECT_LT(std::abs(got - exact), 1.0) << count << " parcels, class " << diameters[i];
        }
        EXPECT_EQ(d, table.sample(count, 99)) << "an allotment, not a draw: the seed does not change it";
    }
    // By number the fractions are the counts themselves.
    const SizeDistribution byNumber = SizeDistribution::classes({1e-3, 2e-3}, {0.25, 0.75}, DistributionBasis::Number);
    const std::vector<double> d = byNumber.sample(1000, 1);
    EXPECT_EQ(std::count(d.begin(), d.end(), 2e-3), 750);
    EXPECT_NEAR(byNumber.moment(2), 0.25e-6 + 0.75 * 4e-6, 1e-18);
}

TEST(SizeDistribution, RefusesSizeClassesNamingTheClass) {
    auto messageOf = [](const std::vector<double>& d, const std::vector<double>& f) {
        try {
            (void)SizeDistribution::classes(d, f, DistributionBasis::Volume);
        } catch (const InputError& error) {
            return std::string(error.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(messageOf({1e-3, 2e-3}, {0.5, 0.6}).find("sum to 1.1"), std::string::npos);
    EXPECT_NE(messageOf({1e-3, -2e-3}, {0.5, 0.5}).find("particles.size_class[2].diameter"), std::string::npos);
    EXPECT_NE(messageOf({1e-3, 1e-3}, {0.5, 0.5}).find("also class 1"), std::string::npos);
    EXPECT_NE(messageOf({}, {}).find("at least one class"), std::string::npos);
}
