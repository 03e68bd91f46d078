// Gas through a frozen regular array of parcels (with prescribed
// ε): one parcel at the centre of every hexahedron of a slip-walled channel, sized so that the centroid
// voidage is the prescribed ε, held at rest. The coupling maps the voidage, evaluates the drag law at the
// gas's slip and hands K_k = Σ K_i / V_k to the gas; in steady uniform flow Model A reduces to
// ε dp/dx = −β u with u = U/ε, so the gas's pressure gradient must equal the law's closed form
//   ΔP/L = β(ε, Re) U / ε²,  Re = ε ρ d0 u / μ = ρ d0 U / μ,
// written out here from the papers: Gidaspow (1994) below ε = 0.8 is Ergun (1952),
//   ΔP/L = 150 φ² μ U / (ε³ d0²) + 1.75 φ ρ U² / (ε³ d0),
// and above it Wen & Yu (1966), ΔP/L = ¾ C_d φ ρ U² ε^(−4.65) / d0 with Schiller–Naumann C_d at Re;
// within 0.5 %. The parcels are coarse-grained (l > 1): K_k does not depend on l at a given ε.
#include <gtest/gtest.h>

#include <cmath>

#include "FrozenBed.hpp"

using namespace cgdem;

namespace {
constexpr double rhoG = 1.2, mu = 1.8e-5, d0 = 1.52e-3, rhoP = 2523.0;

double ergunGradient(double eps, double U) {
    const double phi = 1.0 - eps;
    return 150.0 * phi * phi * mu * U / (eps * eps * eps * d0 * d0) + 1.75 * phi * rhoG * U * U / (eps * eps * eps * d0);
}

double wenYuGradient(double eps, double U) {
    const double re = rhoG * d0 * U / mu, cd = 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687));
    return 0.75 * cd * (1.0 - eps) * rhoG * U * U * std::pow(eps, -4.65) / d0;
}

coupling::test::FrozenBedResult frozenArray(const std::string& law, double eps, double superficial) {
    coupling::test::FrozenBedSpec spec;
    spec.drag = law;
    spec.superficialVelocity = superficial;
    spec.gasDensity = rhoG;
    spec.gasViscosity = mu;
    const double h = spec.cellSize;
    dem::ParcelArrays parcels(false);
    const double parcelDiameter = std::cbrt(6.0 / M_PI * (1.0 - eps) * h * h * h);
    for (int i = 0; i < spec.cells[0]; ++i)
        for (int j = 0; j < spec.cells[1]; ++j)
            for (int k = 0; k < spec.cells[2]; ++k)
                coupling::test::addParcel(parcels, (mesh::Vec3(i, j, k) + mesh::Vec3::Constant(0.5)) * h, d0, parcelDiameter / d0, rhoP);
    return coupling::test::frozenBed(spec, parcels);
}
} // namespace

TEST(CouplingFrozenArray, PressureGradientIsTheDragLawsClosedForm) {
    struct Case { const char* law; double eps, superficial, expected; const char* branch; };
    const Case cases[] = {
        {"gidaspow", 0.5, 0.5, ergunGradient(0.5, 0.5), "Gidaspow, Ergun branch"},
        {"gidaspow", 0.5, 0.05, ergunGradient(0.5, 0.05), "Gidaspow, Ergun branch, viscous"},
        {"ergun", 0.45, 0.3, ergunGradient(0.45, 0.3), "Ergun"},
        {"gidaspow", 0.9, 0.5, wenYuGradient(0.9, 0.5), "Gidaspow, Wen-Yu branch"},
        {"wen_yu", 0.7, 1.0, wenYuGradient(0.7, 1.0), "Wen-Yu"},
    };
    for (const Case& c : cases) {
        const coupling::test::FrozenBedResult r = frozenArray(c.law, c.eps, c.superficial);
        double voidageError = 0.0;
        for (double e : r.voidage) voidageError = std::max(voidageError, std::abs(e - c.eps));
        std::printf("%-34s eps %.2f U %.2f m/s: dP/L %.6g Pa/m, closed form %.6g (%+.3f %%), max |u - U/eps| %.2g\n", c.branch,
                    c.eps, c.superficial, r.pressureGradient, c.expected, 100 * (r.pressureGradient / c.expected - 1), r.maxSpeedDeviation);
        EXPECT_LT(voidageError, 1e-12) << c.branch;
        EXPECT_TRUE(r.converged) << c.branch;
        EXPECT_NEAR(r.pressureGradient, c.expected, 0.005 * c.expected) << c.branch;
        EXPECT_LT(r.maxSpeedDeviation, 1e-4) << c.branch;
    }
}
