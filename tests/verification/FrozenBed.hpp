#pragma once
// Gas through parcels held at rest (frozen beds and arrays): a slip-walled hexahedral channel along x
// with a velocity inlet at x− and a pressure outlet at x+, no gravity. Each gas step the coupling maps
// the voidage (centroid), evaluates the drag at the gas's slip (explicit form: frozen parcels feel
// K_i (u − 0)) and hands K_k to the gas, until the flow is steady; the measured pressure gradient is
// the slab-averaged pressure difference between the first and last cell layers over their distance.
#include <array>
#include <string>

#include "CouplingTestSupport.hpp"
#include "GasTestSupport.hpp"

namespace cgdem::coupling::test {

struct FrozenBedSpec {
    std::array<int, 3> cells{20, 3, 3};
    double cellSize = 4e-3;                 // hexahedron edge [m]
    std::string drag = "gidaspow";
    double gasDensity = 1.2, gasViscosity = 1.8e-5;
    double superficialVelocity = 0.1;       // U at the inlet [m/s]
    double dt = 5e-3;                       // gas step [s]
    int steps = 40;
};

struct FrozenBedResult {
    double pressureGradient = 0.0;          // −dp/dx [Pa/m]
    double meanVoidage = 0.0;               // volume-weighted cell voidage
    std::vector<double> voidage;            // ε_k
    double maxSpeedDeviation = 0.0;         // max |u − U/ε_k| / (U/ε_k)
    bool converged = true;
};

inline mesh::Vec3 frozenBedSize(const FrozenBedSpec& spec) {
    return mesh::Vec3(spec.cells[0], spec.cells[1], spec.cells[2]) * spec.cellSize;
}

inline FrozenBedResult frozenBed(const FrozenBedSpec& spec, dem::ParcelArrays& parcels) {
    mesh::BoxSpec box;
    box.upper = frozenBedSize(spec);
    box.cells = spec.cells;
    box.type = mesh::CellType::Hexa;
    box.sideNames = {"inlet", "outlet", "sides", "sides", "sides", "sides"};
    auto mesh = gas::test::boxMesh(box);

    gas::GasSettings gasSettings;
    gasSettings.density = spec.gasDensity;
    gasSettings.viscosity = spec.gasViscosity;
    gasSettings.gravity = mesh::Vec3::Zero();
    auto inlet = gas::test::boundaryOf("inlet", BoundaryType::VelocityInlet);
    inlet.normalVelocity = spec.superficialVelocity;
    gas::GasSolver solver = gas::test::makeSolver(
        mesh, gasSettings,
        {{"inlet", inlet}, {"outlet", gas::test::boundaryOf("outlet", BoundaryType::PressureOutlet)}, {"sides", gas::test::boundaryOf("sides", BoundaryType::SlipWall)}});

    CouplingSettings settings;
    settings.drag = spec.drag;
    settings.implicitDrag = false;
    settings.gasDensity = spec.gasDensity;
    settings.gasViscosity = spec.gasViscosity;
    settings.gravity = mesh::Vec3::Zero();
    settings.minVoidage = 0.2;
    Rig rig(mesh, settings);
    rig.locate(parcels);
    rig.coupling.mapVoidage(parcels);
    rig.coupling.finishVoidage();
    FrozenBedResult out;
    out.voidage = rig.coupling.voidage();
    double volume = 0.0;
    for (mesh::Index c = 0; c < mesh->nCells(); ++c) {
        out.meanVoidage += out.voidage[c] * mesh->cellVolumes[c];
        volume += mesh->cellVolumes[c];
    }
    out.meanVoidage /= volume;

    gas::GasState& gas = solver.state();
    for (mesh::Index c = 0; c < mesh->nCells(); ++c) gas.voidage[c] = out.voidage[c];
    gas.voidageOld = gas.voidage;
    gas.voidageOldOld = gas.voidage;
    const double U = spec.superficialVelocity;
    solver.setVelocity([&](const mesh::Vec3&) { return mesh::Vec3(U / out.meanVoidage, 0, 0); });
    const std::vector<mesh::Vec3> noOtherForce(parcels.size(), mesh::Vec3::Zero());
    for (int step = 0; step < spec.steps; ++step) {
        rig.coupling.computeDrag(parcels, noOtherForce, {&gas.velocity, &solver.pressureGradient()}, spec.dt);
        rig.coupling.exchange(parcels.size(), parcels.cell);
        for (mesh::Index c = 0; c < mesh->nCells(); ++c) {
            gas.exchangeCoefficient[c] = rig.coupling.exchangeCoefficient()[c];
            gas.exchangeSource.row(c) = rig.coupling.exchangeSource()[c].transpose();
        }
        out.converged = solver.advance(spec.dt).converged && out.converged;
    }
    for (mesh::Index c = 0; c < mesh->nCells(); ++c) {
        const double expected = U / out.voidage[c];
        out.maxSpeedDeviation =
            std::max(out.maxSpeedDeviation, (gas.velocity.row(c).transpose() - mesh::Vec3(expected, 0, 0)).norm() / expected);
    }
    const gas::ScalarField p = solver.staticPressure();
    const double h = spec.cellSize;
    double up = 0.0, down = 0.0;
    int nUp = 0, nDown = 0;
    for (mesh::Index c = 0; c < mesh->nCells(); ++c) {
        const double x = mesh->cellCentres[c].x();
        if (x < h) { up += p[c]; ++nUp; }
        if (x > (spec.cells[0] - 1) * h) { down += p[c]; ++nDown; }
    }
    out.pressureGradient = (up / nUp - down / nDown) / ((spec.cells[0] - 1) * h);
    return out;
}

} // namespace cgdem::coupling::test
