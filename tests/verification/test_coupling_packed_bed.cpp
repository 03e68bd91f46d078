// Frozen random packed bed vs Ergun: the paper's 1.52 mm glass (Jurtz et al. 2020) as
// random non-overlapping particles (l = 1) at ε ≈ 0.4 filling a slip-walled channel (periodic packing,
// so no wall layer of higher voidage), air through it at U/U_mf = 0.2, 0.5 and 0.8, U_mf from Ergun's
// balance with the bed weight at the bed's ε. The gas's ΔP/L (Gidaspow drag, its Ergun branch, on the
// cell voidage of the centroid mapping) must match Ergun (1952) at the bed's mean ε,
//   ΔP/L = 150 (1 − ε)² μ U / (ε³ d²) + 1.75 (1 − ε) ρ U² / (ε³ d),
// within 10 %: the cells hold ~30 particles each, so the local voidage scatters and the gas takes the
// more open paths.
#include <gtest/gtest.h>

#include <cmath>

#include "FrozenBed.hpp"
#include "RandomPacking.hpp"

using namespace cgdem;

namespace {
constexpr double d = 1.52e-3, rhoP = 2523.0, rhoG = 1.2, mu = 1.8e-5, g = 9.81;

double ergun(double eps, double U) {
    const double phi = 1.0 - eps;
    return 150.0 * phi * phi * mu * U / (eps * eps * eps * d * d) + 1.75 * phi * rhoG * U * U / (eps * eps * eps * d);
}

// U at which Ergun's ΔP/L carries the buoyant bed weight (1 − ε)(ρp − ρg) g.
double minimumFluidization(double eps) {
    double lo = 0.0, hi = 10.0;
    for (int k = 0; k < 200; ++k) {
        const double U = 0.5 * (lo + hi);
        (ergun(eps, U) > (1.0 - eps) * (rhoP - rhoG) * g ? hi : lo) = U;
    }
    return 0.5 * (lo + hi);
}
} // namespace

TEST(CouplingPackedBed, FrozenRandomBedFollowsErgun) {
    coupling::test::FrozenBedSpec spec;
    spec.cells = {12, 4, 4};
    spec.cellSize = 3.0 * d;
    spec.gasDensity = rhoG;
    spec.gasViscosity = mu;
    spec.drag = "gidaspow";
    const std::vector<mesh::Vec3> centres = coupling::test::randomPacking(coupling::test::frozenBedSize(spec), d, 0.6);
    // Non-overlapping (minimum image in the periodic box), checked by brute force.
    const mesh::Vec3 size = coupling::test::frozenBedSize(spec);
    double closest = size.norm();
    for (std::size_t i = 0; i < centres.size(); ++i)
        for (std::size_t j = i + 1; j < centres.size(); ++j) {
            mesh::Vec3 r = centres[j] - centres[i];
            for (int k = 0; k < 3; ++k) r[k] -= size[k] * std::round(r[k] / size[k]);
            closest = std::min(closest, r.norm());
        }
    EXPECT_GE(closest, d);
    dem::ParcelArrays parcels(false);
    for (const auto& x : centres) coupling::test::addParcel(parcels, x, d, 1.0, rhoP);
    const double bedVoidage = 1.0 - centres.size() * M_PI / 6 * d * d * d / coupling::test::frozenBedSize(spec).prod();
    const double umf = minimumFluidization(bedVoidage);
    std::printf("%zu particles, closest centres %.5g d, bed voidage %.4f, Ergun U_mf %.4g m/s\n", centres.size(), closest / d,
                bedVoidage, umf);
    EXPECT_NEAR(bedVoidage, 0.4, 0.005);
    for (double ratio : {0.2, 0.5, 0.8}) {
        spec.superficialVelocity = ratio * umf;
        const coupling::test::FrozenBedResult r = coupling::test::frozenBed(spec, parcels);
        double lo = 1.0, hi = 0.0;
        for (double e : r.voidage) { lo = std::min(lo, e); hi = std::max(hi, e); }
        const double expected = ergun(bedVoidage, spec.superficialVelocity);
        std::printf("U/U_mf %.1f: dP/L %.6g Pa/m, Ergun %.6g (%+.2f %%); cell voidage %.3f..%.3f (mean %.4f)\n", ratio,
                    r.pressureGradient, expected, 100 * (r.pressureGradient / expected - 1), lo, hi, r.meanVoidage);
        EXPECT_TRUE(r.converged);
        EXPECT_NEAR(r.meanVoidage, bedVoidage, 1e-12);
        EXPECT_NEAR(r.pressureGradient, expected, 0.10 * expected) << "U/U_mf " << ratio;
    }
}
