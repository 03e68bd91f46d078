#pragma once
// The primary-particle size distribution of [particles]: monodisperse, a truncated log-normal, or a
// table of discrete size classes (sieve fractions).
//
// A log-normal by number with number median d_n and ln σ_g = s is a log-normal by volume (mass) with the
// same σ_g and median d_n e^{3s²}, and its moments are E[d^k] = d_n^k e^{k²s²/2} (Hatch & Choate 1929), so
// d32 = E[d³]/E[d²] = d_n e^{2.5 s²}. The distribution is truncated at σ_g^(±cutoff) around the median of
// the basis it is given in (number or volume); in the number variable z = ln(d/d_n)/s that is z ∈ [a, b] with
// a = −c + o, b = c + o, o = 0 (number) or 3s (volume), and the truncated moments are
//   E[d^k] = d_n^k e^{k²s²/2} [Φ(b − ks) − Φ(a − ks)] / [Φ(b) − Φ(a)].
// The characteristic diameter the user gives (d32, or d50 of the basis) is that of the truncated
// distribution: d_n follows from it exactly. Every parcel stands for l³ primaries of one diameter, so parcel
// diameters are drawn by number.
//
// Size classes: diameters d_i with fractions f_i by number or by volume (mass); a volume fraction is a number
// fraction n_i ∝ f_i / d_i³. The parcels of a class are allotted, not drawn: class i gets the nearest integer
// to N n_i, the remainders going to the largest fractional parts (Hamilton's method), so the mass fractions
// of a fill are the table's to within one parcel per class whatever the seed.
#include <cstddef>
#include <vector>

#include "engine/graph/CaseParams.hpp"

namespace cgdem::dem {

class SizeDistribution {
public:
    static SizeDistribution monodisperse(double diameter);
    // diameter: the d32, or the d50 of the basis (characteristic); geometricStd σ_g > 1; cutoff c > 0.
    static SizeDistribution logNormal(double diameter, CharacteristicDiameter characteristic, DistributionBasis basis,
                                      double geometricStd, double cutoff);
    // diameters [m] and fractions (summing to 1 within 1e-6) by number or by volume.
    static SizeDistribution classes(const std::vector<double>& diameters, const std::vector<double>& fractions,
                                    DistributionBasis basis);
    // From [particles] (InputError naming the key for an invalid combination).
    static SizeDistribution fromParams(const ParticleParams& particles);

    bool isMonodisperse() const { return logStd_ == 0.0 && classDiameters_.size() <= 1; }
    double numberMedian() const { return numberMedian_; }
    double smallest() const;   // truncation bounds [m]
    double largest() const;
    double moment(int k) const;                 // E[d^k] by number of the truncated distribution [m^k]
    double sauterDiameter() const { return moment(3) / moment(2); }
    double medianByNumber() const;
    double medianByVolume() const;
    // Size classes (largest first) and their number fractions; empty for the continuous forms.
    const std::vector<double>& classDiameters() const { return classDiameters_; }
    const std::vector<double>& classNumberFractions() const { return classNumberFractions_; }
    // `count` diameters drawn by number with a seeded generator (deterministic for a seed), largest first.
    std::vector<double> sample(std::size_t count, unsigned seed) const;

private:
    double numberMedian_ = 0.0;
    double logStd_ = 0.0;        // s = ln σ_g
    double lower_ = 0.0, upper_ = 0.0;   // truncation in z = ln(d / d_n) / s
    // Size classes, largest first, with their number fractions (empty for the two continuous forms).
    std::vector<double> classDiameters_, classNumberFractions_;
    double classMedian(int weightExponent) const;
};

} // namespace cgdem::dem
