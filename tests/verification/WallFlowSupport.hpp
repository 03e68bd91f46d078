#pragma once
// Shared pieces of the fully developed wall-flow tests (turbulent channel and pipe): the streamwise pressure
// slope of a developed run, and the grid-converged 1D solution of the same model that is their reference.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "engine/gas/CellFields.hpp"
#include "engine/gas/RealizableKEpsilon.hpp"
#include "engine/gas/WallFunctions.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::gas::test {

// Least-squares slope dp/dx of the cell pressures against the cell-centre x over from < x < to [Pa/m].
inline double pressureSlope(const mesh::Mesh& mesh, const ScalarField& pressure, double from, double to) {
    double sx = 0, sp = 0, sxx = 0, sxp = 0;
    long n = 0;
    for (mesh::Index c = 0; c < mesh.nCells(); ++c) {
        const double x = mesh.cellCentres[c].x();
        if (x < from || x > to) continue;
        sx += x; sp += pressure[c]; sxx += x * x; sxp += x * pressure[c]; ++n;
    }
    return (n * sxp - sx * sp) / (n * sxx - sx * sx);
}

// The solution of a tridiagonal system (lower[0] and upper[n-1] unused) by the Thomas algorithm; the
// arguments are taken by value because the elimination overwrites them.
inline std::vector<double> solveTridiagonal(const std::vector<double>& lower, std::vector<double> diagonal,
                                            const std::vector<double>& upper, std::vector<double> rhs) {
    const int n = static_cast<int>(diagonal.size());
    std::vector<double> x(n);
    for (int i = 1; i < n; ++i) {
        const double m = lower[i] / diagonal[i - 1];
        diagonal[i] -= m * upper[i - 1];
        rhs[i] -= m * rhs[i - 1];
    }
    x[n - 1] = rhs[n - 1] / diagonal[n - 1];
    for (int i = n - 2; i >= 0; --i) x[i] = (rhs[i] - upper[i] * x[i + 1]) / diagonal[i];
    return x;
}

// The converged fully developed wall layer in wall units (u_tau = nu = 1) on y0+ < y+ < outer+, y0+ the
// centre of the wall-adjacent cell, where the standard wall functions give k+ = Cmu^(-1/2) and
// e+ = 1 / (kappa y0+) (Dirichlet) and u+ = ln(E y0+) / kappa; zero flux at outer+. The total stress is
// (1 + nu_t+) du+/dy+ = stress(y+) (the momentum balance), and k and e follow the realizable model of
// RealizableKEpsilon.hpp for this pure shear (S = |du/dy|, W = 0, so As = sqrt(6) cos(pi/6) and
// Cmu = 1 / (A0 + As k S / e)) with the diffusion (1/m) d/dy(m (1 + nu_t+ / sigma) dphi/dy), m = metric(y+)
// (1 for a channel, r+ = R+ − y+ for a pipe), on n cells stretched geometrically from y0+ to outer+.
// sqrtNuE = false drops the sqrt(nu e) of the realizable C2 term (a check of the solver against the log law).
struct WallLayerProfile {
    std::vector<double> y, u, eddyViscosity;   // at the cell centres [wall units]
    double change = 0.0;                       // last relative change of nu_t+ (converged below 1e-11)
};

template <class Metric, class Stress>
WallLayerProfile convergedWallLayer(double outerPlus, double y0Plus, int n, Metric metric, Stress stress,
                                    bool sqrtNuE = true) {
    const double kappa = wall::kKappa, cmuWall = wall::kEquilibriumCmu;
    const double as = std::sqrt(6.0) * std::cos(std::numbers::pi / 6.0);
    std::vector<double> yf(n + 1), yc(n), k(n), e(n), nut(n), strain(n);
    for (int i = 0; i <= n; ++i) yf[i] = y0Plus * std::pow(outerPlus / y0Plus, static_cast<double>(i) / n);
    for (int i = 0; i < n; ++i) yc[i] = 0.5 * (yf[i] + yf[i + 1]);
    const double kWall = 1.0 / std::sqrt(cmuWall), eWall = 1.0 / (kappa * y0Plus);
    for (int i = 0; i < n; ++i) {
        k[i] = kWall;
        e[i] = 1.0 / (kappa * yc[i]);
        nut[i] = cmuWall * k[i] * k[i] / e[i];
    }
    auto faceNut = [&](int i) {   // face i between cells i - 1 and i; face 0 is the wall-cell centre y0+
        if (i == 0) return kappa * y0Plus;
        const double w = (yc[i] - yf[i]) / (yc[i] - yc[i - 1]);
        return w * nut[i - 1] + (1.0 - w) * nut[i];
    };
    // (1/m) d/dy(m (1 + nu_t / sigma) dphi/dy) + source - rate phi = 0, phi(y0+) = wallValue.
    auto solve = [&](double sigma, const std::vector<double>& source, const std::vector<double>& rate, double wallValue) {
        std::vector<double> lower(n), diagonal(n), upper(n), rhs(n);
        for (int i = 0; i < n; ++i) {
            const double volume = metric(yc[i]) * (yf[i + 1] - yf[i]);
            const double west = metric(yf[i]) * (1.0 + faceNut(i) / sigma) / (yc[i] - (i == 0 ? y0Plus : yc[i - 1]));
            const double east =
                i == n - 1 ? 0.0 : metric(yf[i + 1]) * (1.0 + faceNut(i + 1) / sigma) / (yc[i + 1] - yc[i]);
            lower[i] = i == 0 ? 0.0 : -west;
            upper[i] = -east;
            diagonal[i] = west + east + rate[i] * volume;
            rhs[i] = source[i] * volume + (i == 0 ? west * wallValue : 0.0);
        }
        return solveTridiagonal(lower, diagonal, upper, rhs);
    };
    WallLayerProfile profile;
    profile.change = 1.0;
    for (int iteration = 0; iteration < 5000 && profile.change > 1e-11; ++iteration) {
        std::vector<double> source(n), rate(n);
        for (int i = 0; i < n; ++i) {
            strain[i] = stress(yc[i]) / (1.0 + nut[i]);
            source[i] = realizable::c1(strain[i] * k[i] / e[i]) * strain[i] * e[i];
            rate[i] = realizable::kC2 * e[i] / (k[i] + (sqrtNuE ? std::sqrt(e[i]) : 0.0));
        }
        const std::vector<double> eNew = solve(realizable::kSigmaDissipation, source, rate, eWall);
        for (int i = 0; i < n; ++i) {
            e[i] = 0.7 * e[i] + 0.3 * eNew[i];
            source[i] = nut[i] * strain[i] * strain[i];
            rate[i] = e[i] / k[i];
        }
        const std::vector<double> kNew = solve(realizable::kSigmaK, source, rate, kWall);
        profile.change = 0.0;
        for (int i = 0; i < n; ++i) {
            k[i] = 0.7 * k[i] + 0.3 * kNew[i];
            const double viscosity = k[i] * k[i] / e[i] / (realizable::kA0 + as * k[i] * strain[i] / e[i]);
            profile.change = std::max(profile.change, std::abs(viscosity - nut[i]) / nut[i]);
            nut[i] = viscosity;
        }
    }
    // u+ from the stress, trapezoidal from the wall function's u+ at y0+.
    double y = y0Plus, u = std::log(wall::kLogLawE * y0Plus) / kappa, slope = stress(y0Plus) / (1.0 + kappa * y0Plus);
    profile.u.resize(n);
    for (int i = 0; i < n; ++i) {
        const double nextSlope = stress(yc[i]) / (1.0 + nut[i]);
        u += 0.5 * (slope + nextSlope) * (yc[i] - y);
        profile.u[i] = u;
        y = yc[i]; slope = nextSlope;
    }
    profile.y = std::move(yc);
    profile.eddyViscosity = std::move(nut);
    return profile;
}

// ∫ u+ m dy+ over the viscous and log layer 0 < y+ < y0+ below the first cell centre, with the law of the
// wall (u+ = y+ below 11.225, the log law above), by the midpoint rule on 20 000 steps.
template <class Metric>
double innerLayerIntegral(double y0Plus, Metric metric) {
    double integral = 0.0;
    const int innerSteps = 20000;
    for (int j = 0; j < innerSteps; ++j) {
        const double yi = (j + 0.5) * y0Plus / innerSteps;
        integral += (yi < wall::kYPlusLaminar ? yi : std::log(wall::kLogLawE * yi) / wall::kKappa) * metric(yi) * y0Plus /
                    innerSteps;
    }
    return integral;
}

} // namespace cgdem::gas::test
