#pragma once
// Shared pieces of the fully developed wall-flow tests (turbulent channel and pipe): the streamwise pressure
// slope of a developed run, and the tridiagonal solve of their converged 1D reference models.
#include <vector>

#include "engine/gas/CellFields.hpp"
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

} // namespace cgdem::gas::test
