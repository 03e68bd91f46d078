// Lid-driven cavity at Re = U L / nu = 100: centre-line velocity profiles against
// Ghia, Ghia & Shin (1982), J. Comput. Phys. 48, 387-411, Table I (u along the vertical centre line) and
// Table II (v along the horizontal centre line), Re = 100 columns, within 2 % of the lid speed.
// The 2-D problem is a one-cell-thick slab with slip walls front and back; the lid is a velocity inlet
// with a tangential velocity (zero flux), the other sides no-slip walls; no outlet, so the pressure
// level is fixed by the solver.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <cstdio>
#include <vector>

#include "GasTestSupport.hpp"

using namespace cgdem;
using namespace cgdem::gas;

namespace {

struct GhiaPoint { double position, velocity; };

// Table I, Re = 100: y and u / U on x = 0.5.
const std::vector<GhiaPoint> kGhiaU{
    {1.0000, 1.00000},  {0.9766, 0.84123},  {0.9688, 0.78871},  {0.9609, 0.73722},  {0.9531, 0.68717},
    {0.8516, 0.23151},  {0.7344, 0.00332},  {0.6172, -0.13641}, {0.5000, -0.20581}, {0.4531, -0.21090},
    {0.2813, -0.15662}, {0.1719, -0.10150}, {0.1016, -0.06434}, {0.0703, -0.04775}, {0.0625, -0.04192},
    {0.0547, -0.03717}, {0.0000, 0.00000}};
// Table II, Re = 100: x and v / U on y = 0.5.
const std::vector<GhiaPoint> kGhiaV{
    {1.0000, 0.00000},  {0.9688, -0.05906}, {0.9609, -0.07391}, {0.9531, -0.08864}, {0.9453, -0.10313},
    {0.9063, -0.16914}, {0.8594, -0.22445}, {0.8047, -0.24533}, {0.5000, 0.05454},  {0.2344, 0.17527},
    {0.2266, 0.17507},  {0.1563, 0.16077},  {0.0938, 0.12317},  {0.0781, 0.10890},  {0.0703, 0.10091},
    {0.0625, 0.09233},  {0.0000, 0.00000}};

// Linear interpolation of a profile sampled at cell centres (ascending), closed by the wall values.
double interpolate(const std::vector<double>& positions, const std::vector<double>& values, double x) {
    for (std::size_t k = 1; k < positions.size(); ++k)
        if (x <= positions[k]) {
            const double t = (x - positions[k - 1]) / (positions[k] - positions[k - 1]);
            return (1.0 - t) * values[k - 1] + t * values[k];
        }
    return values.back();
}

} // namespace

// 33 x 33 cells, steady state by SIMPLE iterations with relaxation (0.7 / 0.3, three per pseudo step of
// 10 s): converged to 1e-6 per step in ~450 steps, worst deviations 0.35 % (u) and 0.73 % (v) of U. The
// PISO march at dt = 0.1 crept towards the steady state at ~1 % per step and had not arrived after 300.
TEST(GasLidDrivenCavity, Re100CentreLinesMatchGhia) {
    const int n = 33;   // odd: a column and a row of cell centres lie on the centre lines
    const double lid = 1.0;
    mesh::BoxSpec spec;
    spec.upper = Vec3(1.0, 1.0, 1.0 / n);
    spec.cells = {n, n, 1};
    spec.sideNames = {"walls", "walls", "walls", "lid", "sides", "sides"};
    auto mesh = test::boxMesh(spec);
    GasSettings settings;
    settings.density = 1.0;
    settings.viscosity = lid * 1.0 / 100.0;   // Re = 100
    settings.gravity.setZero();
    settings.pressureSolver.tolerance = 1e-8;
    settings.outerCorrectors = 3;
    settings.velocityRelaxation = 0.7;
    settings.pressureRelaxation = 0.3;
    auto lidCondition = test::boundaryOf("lid", BoundaryType::VelocityInlet);
    lidCondition.velocity = Vector3{lid, 0.0, 0.0};
    GasSolver solver = test::makeSolver(mesh, settings, {{"lid", lidCondition}, {"walls", test::boundaryOf("walls", BoundaryType::Wall)},
                                                         {"sides", test::boundaryOf("sides", BoundaryType::SlipWall)}});
    double change = 1.0;
    int steps = 0;
    for (; steps < 1000 && change > 1e-6; ++steps) {
        const VectorField before = solver.state().velocity;
        solver.advance(10.0);
        change = (solver.state().velocity - before).cwiseAbs().maxCoeff();
    }
    EXPECT_LE(change, 1e-6) << "not steady after " << steps << " steps";

    std::vector<std::pair<double, double>> vertical{{0.0, 0.0}, {1.0, lid}}, horizontal{{0.0, 0.0}, {1.0, 0.0}};
    for (mesh::Index c = 0; c < mesh->nCells(); ++c) {
        const Vec3& centre = mesh->cellCentres[c];
        if (std::abs(centre.x() - 0.5) < 1e-9) vertical.emplace_back(centre.y(), solver.state().velocity(c, 0));
        if (std::abs(centre.y() - 0.5) < 1e-9) horizontal.emplace_back(centre.x(), solver.state().velocity(c, 1));
    }
    ASSERT_EQ(static_cast<int>(vertical.size()), n + 2);
    ASSERT_EQ(static_cast<int>(horizontal.size()), n + 2);
    std::sort(vertical.begin(), vertical.end());
    std::sort(horizontal.begin(), horizontal.end());
    std::vector<double> y, u, x, v;
    for (const auto& [position, value] : vertical) { y.push_back(position); u.push_back(value); }
    for (const auto& [position, value] : horizontal) { x.push_back(position); v.push_back(value); }
    double worstU = 0.0, worstV = 0.0;
    for (const auto& point : kGhiaU) worstU = std::max(worstU, std::abs(interpolate(y, u, point.position) - point.velocity * lid));
    for (const auto& point : kGhiaV) worstV = std::max(worstV, std::abs(interpolate(x, v, point.position) - point.velocity * lid));
    std::printf("cavity %dx%d: %d steps, worst |u - Ghia| = %.4f U, worst |v - Ghia| = %.4f U\n", n, n, steps, worstU / lid,
                worstV / lid);
    EXPECT_LE(worstU, 0.02 * lid);
    EXPECT_LE(worstV, 0.02 * lid);
}
