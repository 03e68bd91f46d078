// Random insertion with 10–20 % overlap: a dense random cluster of 300 glass-like
// parcels (d = 2 mm, Y = 10 MPa, ν = 0.3) in which every parcel overlaps at least one neighbour by 0.1–0.2 d
// and none overlaps any by more than 0.2 d, released under gravity in the middle of a closed 30 mm box, with
// Hertz–Mindlin and with the linear spring–dashpot. The stored elastic energy drives the cluster apart at
// several m/s; it must relax, not explode:
//   * without dissipation (e = 1, μ = 0) the integrator creates no energy: the mechanical energy
//     KE + E_elastic + PE stays at or below its initial value, within the velocity-Verlet error;
//   * with e = 0.9, μ = 0.3 every position and velocity stays finite, every parcel inside the box (none lost
//     through a wall), KE never exceeds the initial elastic energy plus all the potential energy there is
//     (the drop of every parcel onto the floor), the mechanical energy never exceeds its initial value
//     (contacts only dissipate; the tangential springs start unloaded), and after 0.4 s the parcels rest on
//     the floor with overlaps below 1 % of d and a kinetic energy orders of magnitude below its peak and
//     still falling.
// Elastic energy of a contact at overlap δ: Hertz (8/15) Y* sqrt(R*) δ^(5/2), the integral of
// F = (4/3) Y* sqrt(R*) δ^(3/2) (Johnson 1985, Contact Mechanics, chapter 4); linear spring ½ k_n δ².
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "../verification/DemTestSupport.hpp"
#include "engine/dem/CoarseGraining.hpp"
#include "engine/dem/LinearSpringDashpot.hpp"

using namespace cgdem;
using namespace cgdem::dem;

namespace {

constexpr double kD = 2e-3;        // parcel diameter [m]
constexpr double kBox = 0.03;      // box edge [m]
constexpr std::size_t kCount = 300;
constexpr double kG = 9.81;

// The cluster: grown from one parcel at the box centre; each new parcel touches a randomly chosen placed one at
// an overlap drawn uniformly in [0.1, 0.2] d, in a random direction, and is kept if it overlaps no other
// placed parcel by more than 0.2 d and stays clear of the walls.
std::vector<Vec3> overlappingCluster(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> normal;
    std::vector<Vec3> x{Vec3::Constant(0.5 * kBox)};
    while (x.size() < kCount) {
        const Vec3 parent = x[std::min<std::size_t>(x.size() - 1, static_cast<std::size_t>(unit(rng) * x.size()))];
        const double overlap = (0.1 + 0.1 * unit(rng)) * kD;
        Vec3 direction(normal(rng), normal(rng), normal(rng));
        const Vec3 candidate = parent + (kD - overlap) * direction.normalized();
        if ((candidate.array() < 0.5 * kD).any() || (candidate.array() > kBox - 0.5 * kD).any()) continue;
        bool fits = true;
        for (const Vec3& other : x) fits &= (candidate - other).norm() >= 0.8 * kD;
        if (fits) x.push_back(candidate);
    }
    return x;
}

struct Overlaps {
    double maxRelative = 0.0;           // largest δ / d over pairs
    double minLargestRelative = 1.0;    // over parcels: its largest δ / d (≥ 0.1 by construction)
    std::size_t pairs = 0;
    double elasticEnergy = 0.0;         // [J] pairs and walls
};

// Overlaps of the current positions (all pairs; walls are the six planes of the box) and their elastic energy
// from the contact law as the solver evaluates it (its effective properties, LIGGGHTS conventions).
Overlaps measureOverlaps(const DemSystem& dem, const std::string& model) {
    const auto& P = dem.parcels;
    Overlaps o;
    auto energy = [&](const PairProperties& pair, double delta) {
        if (model == "hertz_mindlin") return 8.0 / 15.0 * pair.youngs * std::sqrt(pair.radius) * std::pow(delta, 2.5);
        return 0.5 * LinearSpringDashpot::normalStiffness(pair) * delta * delta;
    };
    std::vector<double> largest(P.size(), 0.0);
    for (std::size_t i = 0; i < P.size(); ++i) {
        for (std::size_t j = i + 1; j < P.size(); ++j) {
            const double delta = P.radius[i] + P.radius[j] - (P.position[i] - P.position[j]).norm();
            if (delta <= 0.0) continue;
            ++o.pairs;
            const double relative = delta / (2.0 * std::min(P.radius[i], P.radius[j]));
            o.maxRelative = std::max(o.maxRelative, relative);
            largest[i] = std::max(largest[i], relative);
            largest[j] = std::max(largest[j], relative);
            o.elasticEnergy += energy(dem.pairProperties(i, j), delta);
        }
        for (int axis = 0; axis < 3; ++axis)
            for (double gap : {P.position[i][axis], kBox - P.position[i][axis]})
                if (const double delta = P.radius[i] - gap; delta > 0.0) o.elasticEnergy += energy(dem.wallProperties(i), delta);
    }
    for (double l : largest) o.minLargestRelative = std::min(o.minLargestRelative, l);
    return o;
}

double potentialEnergy(const DemSystem& dem) {   // m g (z − r): zero for every parcel resting on the floor
    double e = 0.0;
    for (std::size_t i = 0; i < dem.parcels.size(); ++i)
        e += dem.parcels.mass[i] * kG * (dem.parcels.position[i].z() - dem.parcels.radius[i]);
    return e;
}

struct Cluster {
    DemSettings settings;
    demtest::BoxWalls box = demtest::makeBoxWalls(Vec3::Zero(), Vec3::Constant(kBox), {3, 3, 3});
    std::unique_ptr<DemSystem> dem;
    std::unique_ptr<WallContacts> walls;
    Overlaps initial;
    double e0 = 0.0;     // initial mechanical energy: elastic + potential (at rest, tangential springs unloaded) [J]
    double pe0 = 0.0;
    double dt = 0.0;
    Cluster(const std::string& model, double restitution, double friction) {
        settings = demtest::baseSettings(model, restitution, friction);
        settings.gravity = Vec3(0, 0, -kG);
        settings.characteristicVelocity = 1.0;   // linear_spring_dashpot: k_n of a 1 m/s impact (LIGGGHTS hooke)
        dem = std::make_unique<DemSystem>(settings);
        walls = std::make_unique<WallContacts>(*dem, box.surface);
        for (const Vec3& x : overlappingCluster(5)) dem->insert(x, Vec3::Zero(), kD);
        initial = measureOverlaps(*dem, model);
        pe0 = potentialEnergy(*dem);
        e0 = initial.elasticEnergy + pe0;
        // The step a case gets by default (time.dem_dt = "auto": 0.2 of the Rayleigh time, CoarseGraining.hpp).
        dt = 0.2 * rayleighTime(0.5 * kD, settings.density, settings.youngsModulus, settings.poissonRatio);
    }
    double mechanicalEnergy(const std::string& model) const {
        return dem->kineticEnergy() + measureOverlaps(*dem, model).elasticEnergy + potentialEnergy(*dem);
    }
};

// Without dissipation (e = 1, μ = 0: no dashpot, no tangential force) the mechanical energy is conserved, so
// any gain is the integrator's. 3000 steps: the explosion (the stored energy is in motion after about 10
// steps, the first wall impacts follow after a few hundred) and many parcel–parcel and wall impacts.
void conservativeExplosion(const std::string& model) {
    Cluster c(model, 1.0, 0.0);
    ASSERT_EQ(c.dem->parcels.size(), kCount);
    double worstGain = -1.0, worstLoss = 0.0, peakKe = 0.0;
    bool finite = true;
    for (long k = 1; k <= 3000; ++k) {
        c.dem->step(c.dt, k);
        if (k > 200 && k % 10 != 0) continue;   // every step through the explosion, then every 10th
        const double ratio = c.mechanicalEnergy(model) / c.e0 - 1.0;
        worstGain = std::max(worstGain, ratio);
        worstLoss = std::min(worstLoss, ratio);
        peakKe = std::max(peakKe, c.dem->kineticEnergy());
        for (std::size_t i = 0; i < c.dem->parcels.size(); ++i)
            finite &= c.dem->parcels.position[i].allFinite() && c.dem->parcels.velocity[i].allFinite();
        ASSERT_TRUE(finite) << "step " << k;
    }
    std::printf("%s, e = 1, mu = 0: E_el %.4g J, PE %.4g J, peak KE %.4g J; E_mech/E0 - 1 within [%.3g, %.3g] over 3000 "
                "steps of %.3g s; final max overlap %.3f d\n",
                model.c_str(), c.initial.elasticEnergy, c.pe0, peakKe, worstLoss, worstGain, c.dt, c.dem->maxOverlapRelative());
    EXPECT_EQ(c.dem->parcels.size(), kCount);
    // Velocity Verlet conserves a shadow energy that differs from E_mech by O((ω Δt)²) of the elastic energy
    // (Hairer, Lubich & Wanner 2003, Geometric Numerical Integration, chapter IX); for a contact released from rest at
    // its largest overlap the measured E_mech then stays below E0: by up to (ω Δt)²/4 of its elastic energy for
    // a linear spring, here ω Δt ≈ 0.25 (linear) and 0.53 (Hertz at δ = 0.2 d). Measured: E_mech/E0 − 1 in
    // [−0.025, −0.006] (Hertz) and [−0.008, −0.0006] (linear), never above 0. The bounds allow 0.5 % of
    // fluctuation upwards (impacts store and return energy with the same O((ω Δt)²) error) and 5 % downwards;
    // an integrator that pumps energy into stiff overlaps drifts past them.
    EXPECT_LE(peakKe, c.e0);
    EXPECT_LE(worstGain, 0.005);
    EXPECT_GE(worstLoss, -0.05);
}

void relaxCluster(const std::string& model) {
    Cluster c(model, 0.9, 0.3);
    DemSystem& dem = *c.dem;
    ASSERT_EQ(dem.parcels.size(), kCount);

    // The case is the one it claims: every parcel overlaps a neighbour by 0.1–0.2 d, none by more than 0.2 d.
    EXPECT_LE(c.initial.maxRelative, 0.2 + 1e-12);
    EXPECT_GE(c.initial.minLargestRelative, 0.1 - 1e-12);
    // The solver's Y* (LIGGGHTS conventions) for two parcels of one material: Y / (2 (1 − ν²)).
    const DemSettings& s = c.settings;
    EXPECT_NEAR(dem.pairProperties(0, 1).youngs, s.youngsModulus / (2.0 * (1.0 - s.poissonRatio * s.poissonRatio)),
                1e-6 * s.youngsModulus);
    double mass = 0.0;
    for (double m : dem.parcels.mass) mass += m;

    const double end = 0.4;
    const long steps = static_cast<long>(end / c.dt);
    const long every = 20;
    double peakKe = 0.0, worstExcess = -1.0, peakSpeed = 0.0;
    std::vector<double> keSamples;   // every `every` steps
    bool finite = true, inside = true;
    for (long k = 1; k <= steps; ++k) {
        dem.step(c.dt, k);
        // The mechanical energy every step through the explosion, then every 200th (the all-pairs sum is the cost).
        if (k <= 200 || k % (10 * every) == 0) worstExcess = std::max(worstExcess, c.mechanicalEnergy(model) / c.e0 - 1.0);
        const double ke = dem.kineticEnergy();
        peakKe = std::max(peakKe, ke);
        if (k % every != 0 && k != steps) continue;
        keSamples.push_back(ke);
        for (std::size_t i = 0; i < dem.parcels.size(); ++i) {
            const Vec3& x = dem.parcels.position[i];
            finite &= x.allFinite() && dem.parcels.velocity[i].allFinite();
            inside &= (x.array() > 0.0).all() && (x.array() < kBox).all();
            peakSpeed = std::max(peakSpeed, dem.parcels.velocity[i].norm());
        }
        ASSERT_TRUE(finite) << "step " << k;
        ASSERT_TRUE(inside) << "a parcel left the box at step " << k;
    }
    const Overlaps last = measureOverlaps(dem, model);
    const std::size_t n = keSamples.size(), tenth = n / 10;
    double lastTenth = 0.0, previousTenth = 0.0;
    for (std::size_t i = n - tenth; i < n; ++i) lastTenth += keSamples[i];
    for (std::size_t i = n - 2 * tenth; i < n - tenth; ++i) previousTenth += keSamples[i];
    std::printf("%s, e = 0.9, mu = 0.3: %zu parcels, %zu initial contacts, largest overlap per parcel %.3f–%.3f d, "
                "E_el %.4g J, PE %.4g J (E0 %.3g J/kg), %ld steps of %.3g s: peak KE %.4g J (%.3g of E0), peak speed "
                "%.3g m/s, worst E_mech/E0 - 1 %.3g; final max overlap %.4f d (solver %.4f), KE %.3g J (%.3g of peak), "
                "KE last/previous tenth of the run %.3g\n",
                model.c_str(), dem.parcels.size(), c.initial.pairs, c.initial.minLargestRelative, c.initial.maxRelative,
                c.initial.elasticEnergy, c.pe0, c.e0 / mass, steps, c.dt, peakKe, peakKe / c.e0, peakSpeed, worstExcess,
                last.maxRelative, dem.maxOverlapRelative(), keSamples.back(), keSamples.back() / peakKe,
                lastTenth / previousTenth);
    EXPECT_EQ(dem.parcels.size(), kCount);
    EXPECT_EQ(dem.counters.lost, 0);
    // No energy from nowhere: KE stays below the stored elastic energy plus all the potential energy there is
    // (E0, PE measured from the floor), and the mechanical energy never exceeds E0 by more than the integrator
    // allowance of the conservative runs above (measured: it is 2 % (Hertz) and 0.14 % (linear) below E0 after
    // the first step and falls from there).
    EXPECT_LE(peakKe, c.e0);
    EXPECT_LE(worstExcess, 0.005);
    // Relaxed: settled on the floor under gravity. A bed of one or two layers of 2 mm parcels carries a few
    // parcel weights per contact, an overlap of order 1e-3 d at Y = 10 MPa; 1 % of d is the packed-bed
    // criterion of the settled-bed test (test_dem_bed.cpp).
    EXPECT_LT(last.maxRelative, 0.01);
    EXPECT_LT(dem.maxOverlapRelative(), 0.01);
    // Decaying: the kinetic energy at the end is orders of magnitude below its peak and still falling.
    EXPECT_LT(keSamples.back(), 1e-4 * peakKe);
    EXPECT_LT(lastTenth, previousTenth);
}

} // namespace

TEST(OverlappingInsertion, HertzMindlinConservesEnergyWithoutDissipation) { conservativeExplosion("hertz_mindlin"); }
TEST(OverlappingInsertion, LinearSpringDashpotConservesEnergyWithoutDissipation) { conservativeExplosion("linear_spring_dashpot"); }
TEST(OverlappingInsertion, HertzMindlinRelaxesWithoutExplosion) { relaxCluster("hertz_mindlin"); }
TEST(OverlappingInsertion, LinearSpringDashpotRelaxesWithoutExplosion) { relaxCluster("linear_spring_dashpot"); }
