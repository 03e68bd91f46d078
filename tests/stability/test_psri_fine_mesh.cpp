// Hard case "l³ = 300 000 FCC bed on an 11 mm mesh": the real cases/psri_semicircular/case.toml
// (Jurtz et al. 2020, Sec. 3.2: FCC of 64 µm, 1200 kg/m³, PBCG at l = 300 000^(1/3) = 66.943, so parcels of
// 4.28 mm, air at 0.107 m/s, Gidaspow drag without smoothing) on its own 11 mm mesh (95 004 hexahedra + 546
// prisms, 3.0 m column), run in process for the first gas steps from the paper's dense start (a
// face-centred cubic fill at 49 % solids, cases/psri_semicircular/README.md). At 0.107 m/s, about 50 U_mf of
// this powder (U_mf ≈ 2 mm/s from Ergun's balance), the drag on the packed bed is ten times its weight: the bed
// must lift off the distributor, the inlet pressure swings by kPa between gas steps, and the exchange is the
// stiff one of a fine powder (primary relaxation time ≈ 2 ms) in cells that each hold a dozen parcels, where
// one parcel crossing a face moves 4 % of a cell's voidage. It must run with every field finite, the voidage
// inside [min_voidage, 1], no parcel lost, the kinetic energy bounded and never more energy in the parcels than
// the gas brought in, and the gas continuity per step within 1e-8.
//
// Kept cheap as the quick scene of tests/verification/test_paper_scenes_quick.cpp is, but with the case's
// mesh and scale factor: 30 000 parcels (a 7 cm bed instead of 1.66 m), L2 contact scaling and E = 1e6 Pa
// (the L3 contact at l = 67 needs a 1.1 µs DEM step) and the quick scene's gas step of 0.4 ms; the case's
// own reverse Cuthill–McKee renumbering and two-level pressure preconditioner. What remains costs about
// 1.1 s per gas step on one core (≈ 100 pressure iterations of 95 550 cells; 3 s and 1 100 with the
// incomplete Cholesky), so the run is five gas steps (2 ms). The in-process run attaches no writer: it writes no file, in cases/ or elsewhere.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include <tbb/global_control.h>

#include "StabilityRun.hpp"

using namespace cgdem;
using stability::expectStable;

namespace {

namespace fs = std::filesystem;

constexpr double kG = 9.81;
constexpr int kSteps = 5;
constexpr double kDt = 4e-4;   // [s] the quick scene's gas step

const std::vector<std::string>& overrides() {
    static const std::vector<std::string> list = {
        "coarse_graining.contact_scaling=l2", "particles.youngs_modulus=1e6", "particles.count=30000",
        "particles.fill_pattern=lattice", "particles.fill_solids_fraction=0.49", "gas.dt=" + std::to_string(kDt),
        "time.end=" + std::to_string(kSteps * kDt), "mesh.renumber=true", "output.vtk_interval=0",
        "output.probe_interval=0", "output.statistics_from=0"};
    return list;
}

std::span<const double> field(const std::vector<graph::SimulationState::OutputField>& fields, const std::string& name) {
    for (const auto& f : fields)
        if (f.name == name && f.real) return f.real();
    return {};
}

// What the test measures of its own case.
struct PsriWatch {
    long hexahedra = 0, prisms = 0;
    double meanCellSize = 0.0;        // [m] cube root of the mean cell volume
    double meanCellVolume = 0.0;      // [m³]
    double minParcelDiameter = 0.0, maxParcelDiameter = 0.0;   // [m]
    double bedTop = 0.0;              // [m] top of the highest parcel after insertion
    double bedHeight = 0.0;           // [m] Jurtz et al. Eq. 7 mean bed height after insertion
    double bedVoidage = 0.0;          // Eq. 7 bed voidage after insertion
    double inletArea = 0.0;           // [m²]
    double initialPotential = 0.0;    // [J] Σ m g z after insertion (datum: the distributor, z = 0)
    double supplied = 0.0;            // [J] net boundary work of the gas so far
    double worstExcess = -1e300;      // [J] max over steps of (parcels' KE + PE gain) − supplied
    double worstShare = 0.0;          // max over steps of gain / supplied
    double maxInletPressure = 0.0;    // [Pa] area-mean pressure of the inlet cells
    double lastPower = 0.0, lastTime = 0.0;
};

void observe(const graph::SimulationState& s, double inletVelocity, double gasDensity, PsriWatch& j) {
    const mesh::Mesh& mesh = *s.mesh;
    const auto x = s.parcelPositions();
    const auto m = field(s.parcelFields, "mass");
    const auto u = field(s.cellFields, "gas_velocity");
    const auto p = field(s.cellFields, "pressure");
    double potential = 0.0;
    for (std::size_t i = 0; i < m.size(); ++i) potential += m[i] * kG * x[3 * i + 2];
    // The gas's net boundary power: the total head p_rgh + ½ ρ_g |u|² (p_rgh = p − ρ_g g·x, so the
    // hydrostatic head does no net work) of each inlet and outlet face's cell times its volume flux, the
    // case's superficial velocity at the inlet and the cell's u·n at the outlet.
    auto head = [&](mesh::Index c) {
        const double speed2 = u[3 * c] * u[3 * c] + u[3 * c + 1] * u[3 * c + 1] + u[3 * c + 2] * u[3 * c + 2];
        return p[c] + gasDensity * kG * mesh.cellCentres[c].z() + 0.5 * gasDensity * speed2;
    };
    double power = 0.0, inletPressure = 0.0;
    const auto& inlet = mesh.patches[mesh.findPatch("inlet")];
    const double inletArea = mesh.patchArea(mesh.findPatch("inlet"));
    for (mesh::Index f = inlet.start; f < inlet.start + inlet.size; ++f) {
        const double area = mesh.faceAreas[f].norm();
        power += head(mesh.owner[f]) * inletVelocity * area;
        inletPressure += p[mesh.owner[f]] * area / inletArea;
    }
    const auto& outlet = mesh.patches[mesh.findPatch("outlet")];
    for (mesh::Index f = outlet.start; f < outlet.start + outlet.size; ++f) {
        const mesh::Index c = mesh.owner[f];
        power -= head(c) * (u[3 * c] * mesh.faceAreas[f].x() + u[3 * c + 1] * mesh.faceAreas[f].y() + u[3 * c + 2] * mesh.faceAreas[f].z());
    }
    if (s.step == 0) {
        for (const auto type : mesh.cellTypes) {
            j.hexahedra += type == mesh::CellType::Hexa;
            j.prisms += type == mesh::CellType::Prism;
        }
        j.meanCellVolume = mesh.totalVolume() / mesh.nCells();
        j.meanCellSize = std::cbrt(j.meanCellVolume);
        const auto d = field(s.parcelFields, "diameter");
        j.minParcelDiameter = *std::min_element(d.begin(), d.end());
        j.maxParcelDiameter = *std::max_element(d.begin(), d.end());
        for (std::size_t i = 0; i < d.size(); ++i) j.bedTop = std::max(j.bedTop, x[3 * i + 2] + 0.5 * d[i]);
        j.bedHeight = stability::summaryValue(s, "bed.final_height_m");
        j.bedVoidage = stability::summaryValue(s, "bed.final_voidage");
        j.inletArea = inletArea;
        j.initialPotential = potential;
        j.lastPower = power;
        j.lastTime = s.time;
        return;
    }
    // The work over the step just taken by the trapezoidal rule (the inlet pressure swings by kPa between
    // steps while the bed starts to move).
    j.supplied += 0.5 * (power + j.lastPower) * (s.time - j.lastTime);
    j.lastPower = power;
    j.lastTime = s.time;
    j.maxInletPressure = std::max(j.maxInletPressure, inletPressure);
    const double gain = stability::summaryValue(s, "dem.kinetic_energy_j") + potential - j.initialPotential;
    j.worstExcess = std::max(j.worstExcess, gain - j.supplied);
    if (j.supplied > 0.0) j.worstShare = std::max(j.worstShare, gain / j.supplied);
}

} // namespace

TEST(PsriFineMesh, FccBedAtL3Of300000On11mmCellsStaysBounded) {
    tbb::global_control oneThread(tbb::global_control::max_allowed_parallelism, 1);   // the budget is one core
    const fs::path casePath = fs::path(CGDEM_SOURCE_DIR) / "cases" / "psri_semicircular";
    // The case's own numbers (the test does not restate them).
    const CaseParams params = io::loadConfig(casePath, overrides());
    ASSERT_TRUE(params.gas && params.particles);
    const auto inletBc = std::find_if(params.boundaries.begin(), params.boundaries.end(),
                                      [](const BoundaryParams& b) { return b.name == "inlet"; });
    ASSERT_NE(inletBc, params.boundaries.end());
    ASSERT_TRUE(inletBc->normalVelocity.has_value());
    const double U = *inletBc->normalVelocity, rhoG = params.gas->density, mu = params.gas->viscosity;
    const double d0 = params.particles->diameter, rhoP = params.particles->density;
    const double l = params.coarseGraining.scaleFactor, minVoidage = params.coupling.minVoidage;

    PsriWatch j;
    const auto w = stability::runCase(casePath, "psri_fine_mesh", overrides(),
                                      [&](const graph::SimulationState& s) { observe(s, U, rhoG, j); });

    const double parcelDiameter = l * d0;
    const double parcelVolume = std::numbers::pi / 6.0 * std::pow(parcelDiameter, 3);
    // The packed bed's stiffness at its start: Ergun (1952) β at the bed voidage and the superficial
    // velocity, the fixed-bed drag per bed volume β U / ε against the bed's weight per volume φ ρ_p g, and
    // the primary particles' relaxation time τ_p = ρ_p φ / β against the gas step.
    const double eps = j.bedVoidage, phi = 1.0 - eps;
    const double beta = 150.0 * phi * phi * mu / (eps * d0 * d0) + 1.75 * phi * rhoG * U / d0;
    const double dragOverWeight = beta * U / eps / (phi * (rhoP - rhoG) * kG);
    const double tauP = rhoP * phi / beta;
    const double weightPerArea = w.initialMass * kG / j.inletArea;
    std::printf("mesh: %ld cells (%ld hexahedra, %ld prisms), mean cell %.4f m (volume %.4g m3); parcels %.4g-%.4g m at "
                "l^3 = %.6g: d_p / cell %.3f, V_p / V_cell %.4f\n",
                w.cells, j.hexahedra, j.prisms, j.meanCellSize, j.meanCellVolume, j.minParcelDiameter, j.maxParcelDiameter,
                l * l * l, parcelDiameter / j.meanCellSize, parcelVolume / j.meanCellVolume);
    std::printf("bed: top %.4f m, h_p %.4f m, voidage %.4f (Eq. 7), W/A %.1f Pa; fixed-bed drag %.1f x weight, tau_p %.3g s "
                "= %.2f dt_gas; max inlet pressure %.1f Pa\n",
                j.bedTop, j.bedHeight, j.bedVoidage, weightPerArea, dragOverWeight, tauP, tauP / w.dtGas, j.maxInletPressure);
    std::printf("energy: max KE %.3g J; the parcels' KE + PE gain minus the gas's boundary work at most %.3g J "
                "(%.3g J brought in by the end; worst gain / work %.3f)\n",
                w.maxKineticEnergy, j.worstExcess, j.supplied, j.worstShare);

    // Speed bound: a free fall from the bed's top to the distributor plus three times the largest
    // interstitial speed of the inflow, U / ε_min (drag pulls a parcel towards the gas, never past it; the
    // factor covers the displacement flow of parcels crossing faces, which reaches 1.9 m/s in single
    // cells here). Measured: 0.29 m/s against 2.15 m/s.
    expectStable(w, minVoidage, std::sqrt(2.0 * kG * j.bedTop) + 3.0 * U / minVoidage);
    EXPECT_EQ(w.steps, kSteps);
    EXPECT_EQ(w.exited, 0);
    // Energy: drag, contacts and viscosity only dissipate, so the parcels' kinetic plus potential energy
    // can rise by no more than the work the gas brought in through the boundary (mechanical energy balance
    // of the mixture, Gidaspow 1994, "Multiphase Flow and Fluidization", Ch. 1), at every step. Measured:
    // at most 0.60 of it. (The lagged drag exchange of these dense, stiff cells makes energy once the
    // gas step reaches the primary relaxation time, the open issue of cases/psri_semicircular/README.md:
    // the same five steps reach 0.99 of the supply at 1 ms, and at 2 ms and 4 ms give the parcels 0.04 and
    // 0.10 J while the boundary takes 0.002 and 0.04 J out of the column. coupling.energy_budget allows
    // twice the supply plus a tenth of the bed's weight times the 3 m column, 4.4 J here, and does not
    // stop those runs; this check fails them.)
    EXPECT_LE(j.worstExcess, 0.0);

    // The case is what it claims.
    // The paper's 11 mm mesh: 95 004 hexahedra and 546 prisms (cases/psri_semicircular/README.md; within
    // 0.5 % for another gmsh version), cells of 10.3 mm (cube root of the mean volume: 273 layers of
    // 11 mm over a section of 350 quadrangles and triangles of 9.9 mm on average).
    EXPECT_NEAR(static_cast<double>(w.cells), 95550.0, 0.005 * 95550.0);
    EXPECT_GE(j.hexahedra, 0.99 * w.cells);
    EXPECT_EQ(j.hexahedra + j.prisms, w.cells);
    EXPECT_NEAR(j.meanCellSize, 0.011, 0.1 * 0.011);
    // PBCG at l³ = 300 000: every parcel l d0 = 4.284 mm; its diameter is 0.42 of a cell's size and its
    // volume 3.8 % of a cell's, so each cell of the dense bed holds about 13 parcels and the voidage the
    // gas sees moves in steps of 0.04 (a parcel larger than a cell is another hard case,
    // tests/stability/test_coupled_hard_cases.cpp).
    EXPECT_NEAR(l * l * l, 300000.0, 1e-3 * 300000.0);
    EXPECT_NEAR(j.minParcelDiameter, parcelDiameter, 1e-12);
    EXPECT_NEAR(j.maxParcelDiameter, parcelDiameter, 1e-12);
    EXPECT_GT(parcelDiameter / j.meanCellSize, 0.3);
    // The paper's dense start: the lattice at 49 % solids (measured bed voidage 0.536, with the gaps the
    // lattice leaves at the walls and at the top).
    EXPECT_GE(j.bedVoidage, 0.45);
    EXPECT_LE(j.bedVoidage, 0.56);
    // The fine powder's packed bed at 50 U_mf: the fixed-bed drag is many times the bed's weight (measured
    // 10.1 at the bed's voidage), so the gas pushes the bed off the distributor: the inlet's pressure peaks
    // at 13.6 times the bed's weight per area while the bed starts to move (measured 5 717 Pa against
    // 420 Pa).
    EXPECT_GT(dragOverWeight, 5.0);
    EXPECT_GT(j.maxInletPressure, 5.0 * weightPerArea);
}
