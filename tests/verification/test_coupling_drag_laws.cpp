// Drag laws (Ergun, Wen & Yu, Gidaspow, Di Felice, Beetstra et al.) against their closed forms written out
// here from the equations, their limits (finite as Re → 0 and φ → 0; single particle = Schiller–Naumann),
// and the registry.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/coupling/DragLaw.hpp"
#include "mesh/InputError.hpp"

using namespace cgdem;
using namespace cgdem::coupling;

namespace {
constexpr double mu = 1.855e-5, rho = 1.184, d0 = 1.52e-3;

DragInput at(double eps, double slip) { return {eps, eps * rho * d0 * slip / mu, mu, d0}; }

double ergunClosed(double eps, double slip) {
    const double phi = 1 - eps;
    return 150 * phi * phi * mu / (eps * d0 * d0) + 1.75 * phi * rho * slip / d0;
}
double wenYuClosed(double eps, double slip) {
    const double re = eps * rho * d0 * slip / mu;
    const double cd = re <= 1000 ? 24 / re * (1 + 0.15 * std::pow(re, 0.687)) : 0.44;
    return 0.75 * cd * eps * (1 - eps) * rho * slip * std::pow(eps, -2.65) / d0;
}
} // namespace

TEST(DragLaws, ErgunAndWenYuMatchTheirClosedForms) {
    auto ergun = makeDragLaw("ergun"), wenYu = makeDragLaw("wen_yu");
    for (double eps : {0.4, 0.6, 0.8, 0.95})
        for (double slip : {1e-3, 0.1, 1.0, 20.0}) {
            EXPECT_NEAR(ergun->beta(at(eps, slip)), ergunClosed(eps, slip), 1e-12 * ergunClosed(eps, slip));
            EXPECT_NEAR(wenYu->beta(at(eps, slip)), wenYuClosed(eps, slip), 1e-12 * wenYuClosed(eps, slip));
        }
}

TEST(DragLaws, GidaspowSwitchesAndTheBlendIsContinuous) {
    auto g = makeDragLaw("gidaspow"), blend = makeDragLaw("gidaspow_blend");
    EXPECT_DOUBLE_EQ(g->beta(at(0.7, 0.5)), ergunClosed(0.7, 0.5));
    EXPECT_DOUBLE_EQ(g->beta(at(0.85, 0.5)), wenYuClosed(0.85, 0.5));
    // The blend at ε = 0.8 is the mean of both laws, and it has no jump there.
    EXPECT_NEAR(blend->beta(at(0.8, 0.5)), 0.5 * (ergunClosed(0.8, 0.5) + wenYuClosed(0.8, 0.5)), 1e-12 * ergunClosed(0.8, 0.5));
    const double below = blend->beta(at(0.8 - 1e-7, 0.5)), above = blend->beta(at(0.8 + 1e-7, 0.5));
    EXPECT_NEAR(below, above, 1e-4 * below);
}

TEST(DragLaws, DiFeliceAndBeetstraMatchTheirDefinitions) {
    auto df = makeDragLaw("di_felice"), bvk = makeDragLaw("beetstra");
    for (double eps : {0.45, 0.7, 0.9})
        for (double slip : {0.01, 1.0, 10.0}) {
            const double re = eps * rho * d0 * slip / mu, phi = 1 - eps, v0 = M_PI / 6 * d0 * d0 * d0;
            // Di Felice: per-particle force f = (π/8) Cd ρ d² ε^(2−χ) |w| w  ⇔  β = φ f / (V0 w).
            const double chi = 3.7 - 0.65 * std::exp(-std::pow(1.5 - std::log10(re), 2) / 2);
            const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
            const double f = M_PI / 8 * cd * rho * d0 * d0 * std::pow(eps, 2 - chi) * slip * slip;
            EXPECT_NEAR(df->beta(at(eps, slip)), phi * f / (v0 * slip), 1e-10 * phi * f / (v0 * slip));
            // BVK in the paper's form.
            const double F = 10 * phi / (eps * eps) + eps * eps * (1 + 1.5 * std::sqrt(phi)) +
                             0.413 * re / (24 * eps * eps) * (1 / eps + 3 * eps * phi + 8.4 * std::pow(re, -0.343)) /
                                 (1 + std::pow(10, 3 * phi) * std::pow(re, -(1 + 4 * phi) / 2));
            const double beta = 18 * mu * eps * phi * F / (d0 * d0);
            EXPECT_NEAR(bvk->beta(at(eps, slip)), beta, 1e-10 * beta);
        }
}

TEST(DragLaws, FiniteAtRestAndForASingleParticle) {
    for (const char* name : {"ergun", "wen_yu", "gidaspow", "gidaspow_blend", "di_felice", "beetstra"}) {
        auto law = makeDragLaw(name);
        for (double eps : {0.36, 0.6, 0.9, 1.0}) {
            const double b = law->betaPerSolids(at(eps, 0.0));
            EXPECT_TRUE(std::isfinite(b) && b >= 0.0) << name << " at eps " << eps;
        }
        // Re → 0 is continuous.
        const double zero = law->betaPerSolids(at(0.6, 0.0)), small = law->betaPerSolids(at(0.6, 1e-12));
        EXPECT_NEAR(zero, small, 1e-3 * zero + 1e-300) << name;
    }
    // Single particle: V0 β/φ = 3π μ d0 (1 + 0.15 Re^0.687) (Schiller–Naumann Stokes-corrected drag).
    auto wenYu = makeDragLaw("wen_yu");
    const double v0 = M_PI / 6 * d0 * d0 * d0;
    for (double slip : {0.0, 0.01, 1.0}) {
        const double re = rho * d0 * slip / mu;
        const double expected = 3 * M_PI * mu * d0 * (1 + 0.15 * std::pow(re, 0.687));
        EXPECT_NEAR(v0 * wenYu->betaPerSolids(at(1.0, slip)), expected, 1e-12 * expected);
    }
}

TEST(DragLaws, UnknownNameListsTheValidOnes) {
    try {
        makeDragLaw("gidaspw");
        FAIL() << "no error";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_EQ(m.rfind("coupling.drag", 0), 0u) << m;
        EXPECT_NE(m.find("gidaspow_blend"), std::string::npos) << m;
        EXPECT_NE(m.find("beetstra"), std::string::npos) << m;
    }
}

TEST(DragLaws, CoarseGrainingWeight) {
    EXPECT_DOUBLE_EQ(dragWeight(DragScaling::Cubic, 3.0), 27.0);
    EXPECT_DOUBLE_EQ(dragWeight(DragScaling::Square, 3.0), 9.0);
    EXPECT_DOUBLE_EQ(dragWeight(DragScaling::Linear, 3.0), 3.0);
}
