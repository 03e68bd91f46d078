// Manufactured solution for the volume-averaged momentum and continuity equations (Model A) with a
// non-uniform voidage eps(x) and a uniform exchange coefficient K, on hexahedra, tetrahedra and prisms
// (observed L2 order of the velocity >= 1.8 over three refinements).
//
// The superficial velocity q = eps u = curl(0, 0, psi) + curl(psi2, 0, 0) is divergence-free, so steady
// continuity holds exactly, and q . n = 0 on every side of the unit cube:
//   psi = a sin^2(pi x) sin^2(pi y) cos(pi z),  psi2 = b sin(pi x) sin^2(pi y) sin^2(pi z).
// The momentum source S = rho div(eps u u) + eps grad p - div(eps mu grad u) + K u is evaluated at the cell
// centres by fourth-order central differences of these closed forms (step 1e-3: truncation ~1e-10, far
// below the discretisation error), and enters through the solver's explicit source hook; the exact
// velocity is imposed on the boundary through a velocity profile.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "GasTestSupport.hpp"

using namespace cgdem;
using namespace cgdem::gas;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double rho = 1.0, mu = 0.1, exchange = 5.0;

double voidage(const Vec3& x) { return 0.7 + 0.2 * std::sin(1.3 * x.x() + 0.7 * x.y() - 0.9 * x.z() + 0.3); }

Vec3 superficial(const Vec3& x) {
    const double a = 0.5, b = 0.4;
    const double sx = std::sin(pi * x.x()), sy = std::sin(pi * x.y()), sz = std::sin(pi * x.z());
    const double dPsiDy = a * pi * sx * sx * std::sin(2 * pi * x.y()) * std::cos(pi * x.z());
    const double dPsiDx = a * pi * std::sin(2 * pi * x.x()) * sy * sy * std::cos(pi * x.z());
    const double dPsi2Dz = b * pi * sx * sy * sy * std::sin(2 * pi * x.z());
    const double dPsi2Dy = b * pi * sx * std::sin(2 * pi * x.y()) * sz * sz;
    return Vec3(dPsiDy, -dPsiDx + dPsi2Dz, -dPsi2Dy);
}

Vec3 velocity(const Vec3& x) { return superficial(x) / voidage(x); }
double pressure(const Vec3& x) { return 0.5 * std::cos(pi * x.x()) * std::sin(pi * x.y()) * (x.z() + 0.5); }

constexpr double step = 1e-3;
// Fourth-order central first derivative of f along axis j.
double derivative(const std::function<double(const Vec3&)>& f, const Vec3& x, int j) {
    Vec3 e = Vec3::Zero();
    e[j] = step;
    return (-f(x + 2 * e) + 8 * f(x + e) - 8 * f(x - e) + f(x - 2 * e)) / (12 * step);
}

Vec3 source(const Vec3& x) {
    Vec3 s;
    for (int i = 0; i < 3; ++i) {
        double convection = 0.0, diffusion = 0.0;
        for (int j = 0; j < 3; ++j) {
            convection += derivative([&](const Vec3& y) { return superficial(y)[j] * velocity(y)[i]; }, x, j);
            diffusion += derivative(
                [&](const Vec3& y) {
                    return voidage(y) * derivative([&](const Vec3& z) { return velocity(z)[i]; }, y, j);
                },
                x, j);
        }
        s[i] = rho * convection + voidage(x) * derivative(pressure, x, i) - mu * diffusion + exchange * velocity(x)[i];
    }
    return s;
}

// Relative volume-weighted L2 error of the velocity at steady state on an n-division box of `type`.
// Hexahedra march to the steady state with PISO. Tetrahedra and prisms take SIMPLE iterations with
// relaxation (three outer iterations per pseudo step): at dt = 0.05 the viscous number mu dt / (rho h^2)
// exceeds ~1 there, and PISO's lagged non-orthogonal pressure correction then diverges (see the case
// docs' gas notes); for a steady problem relaxation is the appropriate iteration anyway.
double steadyError(mesh::CellType type, int n) {
    mesh::BoxSpec spec;
    spec.cells = {n, n, n};
    spec.type = type;
    spec.sideNames = {"box", "box", "box", "box", "box", "box"};
    auto mesh = test::boxMesh(spec);
    GasSettings settings;
    settings.density = rho;
    settings.viscosity = mu;
    settings.gravity.setZero();
    settings.convection = ConvectionScheme::VanLeer;
    settings.pressureSolver.tolerance = 1e-9;
    settings.momentumSolver.tolerance = 1e-9;
    if (type != mesh::CellType::Hexa) {
        settings.outerCorrectors = 3;
        settings.velocityRelaxation = 0.7;
        settings.pressureRelaxation = 0.3;
    }
    auto box = test::boundaryOf("box", BoundaryType::VelocityInlet);
    box.velocity = Vector3{0.0, 0.0, 0.0};
    GasSolver solver = test::makeSolver(mesh, settings, {{"box", box}});
    solver.boundary().patches[mesh->findPatch("box")].velocityProfile = velocity;
    solver.prescribeVoidage(voidage);
    GasState& state = solver.state();
    for (mesh::Index c = 0; c < mesh->nCells(); ++c) {
        state.exchangeCoefficient[c] = exchange;
        state.exchangeSource.row(c) = source(mesh->cellCentres[c]).transpose();
    }
    solver.setVelocity(velocity);
    double change = 1.0;
    int steps = 0;
    for (; steps < 400 && change > 1e-7; ++steps) {
        const VectorField before = state.velocity;
        solver.advance(0.05);
        change = (state.velocity - before).cwiseAbs().maxCoeff();
    }
    EXPECT_LE(change, 1e-7) << "not steady after " << steps << " steps";
    double error = 0.0, norm = 0.0;
    for (mesh::Index c = 0; c < mesh->nCells(); ++c) {
        const Vec3 exact = velocity(mesh->cellCentres[c]);
        error += mesh->cellVolumes[c] * (state.velocity.row(c).transpose() - exact).squaredNorm();
        norm += mesh->cellVolumes[c] * exact.squaredNorm();
    }
    return std::sqrt(error / norm);
}

// Three refinements. On tetrahedra and prisms the quadratic least-squares gradients (gas.gradient = auto) make
// the viscous and pressure face gradients exact for quadratic fields; with the linear face-neighbour fit the
// tetrahedral error stalls (0.19, 0.15, 0.14 on 4, 8, 16 divisions: an O(1) truncation error).
void expectSecondOrder(mesh::CellType type, int coarse, const char* name) {
    const double e1 = steadyError(type, coarse), e2 = steadyError(type, 2 * coarse), e3 = steadyError(type, 4 * coarse);
    const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
    std::printf("%s: L2 errors %.3e %.3e %.3e, orders %.2f %.2f\n", name, e1, e2, e3, order12, order23);
    EXPECT_GE(order23, 1.8) << name;
    EXPECT_GE(std::log2(e1 / e3) / 2.0, 1.8) << name;   // mean order over the three meshes
    EXPECT_LT(e3, 0.01) << name;
}

} // namespace

TEST(GasManufactured, SecondOrderOnHexahedra) { expectSecondOrder(mesh::CellType::Hexa, 6, "hex"); }
// Tetrahedra 5 -> 10 -> 20 divisions (measured 0.1109, 0.0342, 0.0088: orders 1.70, 1.96), prisms 6 -> 12 -> 24
// (0.0880, 0.0185, 0.0037: 2.25, 2.30). Before the pressure force became the Gauss gradient (GasPressure.cpp)
// the prisms stalled at 1.17 and the tetrahedra at 1.31 on the third mesh. The finest tetrahedral level takes
// about two minutes.
TEST(GasManufactured, SecondOrderOnTetrahedra) { expectSecondOrder(mesh::CellType::Tetra, 5, "tet"); }
TEST(GasManufactured, SecondOrderOnPrisms) { expectSecondOrder(mesh::CellType::Prism, 6, "prism"); }
