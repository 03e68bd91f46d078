// Hard case "packed bed (ε ≈ 0.36) with a central jet": a short in-process run of a spouted
// bed. Air enters only through a small square in the middle of the floor (the rest of the floor is a
// wall, as under a spouted bed, Mathur & Epstein 1974, "Spouted Beds", Academic Press), at 20 m/s into a
// packed bed of the paper's glass (1.52 mm, 2523 kg/m³; Jurtz et al. 2020). The jet empties a channel
// through the bed (the spout) and throws parcels above it (the fountain) while the bed around it (the
// annulus) stays packed: next to cells at the voidage floor whose drag coefficient is large sit gas cells
// at ε → 1 with tens of m/s: a drag coefficient that jumps by orders of magnitude from cell to cell.
// It must run with every field finite, the voidage inside [min_voidage, 1], no parcel lost, the parcel
// balance exact, the kinetic energy bounded by what the jet supplies, the gas continuity per step within
// 1e-8, and the case must be the one it claims: a packed bed at the start and
// a spout at the end.
#include "TestFolder.hpp"
#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <string>

#include <tbb/global_control.h>

#include "StabilityRun.hpp"

using namespace cgdem;
using stability::expectStable;

namespace {

namespace fs = std::filesystem;

constexpr double kG = 9.81;
constexpr double kMinVoidage = 0.35;       // [coupling] min_voidage default
// Column: 48 x 48 mm, 150 mm tall, 6 mm hexahedra (8 x 8 x 25); the jet is the central 12 x 12 mm square
// (2 x 2 cells), a sixteenth of the floor.
constexpr double kWidth = 0.048, kJet = 0.012, kHeight = 0.15, kCell = 0.006;
// The paper's glass and air (Jurtz et al. 2020, Fig. 2), at l = 2: parcels of 3.04 mm, half a cell.
constexpr double kD0 = 1.52e-3, kRhoP = 2523.0, kRhoG = 1.184, kMu = 1.855e-5, kScale = 2.0;
constexpr double kJetVelocity = 20.0;     // [m/s] through the jet square
// 3000 parcels at the lattice fraction 0.66 fill the column to about 31 mm, 2.6 jet widths: deep enough
// that the jet must open a channel, not just a crater.
constexpr long kParcels = 3000;
// The lattice of [particles] fill_solids_fraction holds that fraction only in its interior: next to the
// walls and the floor it leaves a gap of up to one lattice spacing, which in a column 16 parcels wide is
// a large share. Measured (this case at t = 0): fraction 0.62 gives a bed voidage of 0.454 (Jurtz et al.
// 2020 Eq. 7 over the whole bed), 0.66 gives 0.388, 0.70 gives 0.377. 0.66 is the packed bed of the
// case's name (ε ≈ 0.36–0.40; random close packing is 0.36, Scott & Kilgour 1969, J. Phys. D 2, 863) with
// the lattice's neighbours 3.9 % of a diameter apart, so the bed has little room left to settle.
constexpr double kFillFraction = 0.66;
constexpr double kEnd = 0.1;              // [s]: the spout is open within ≈ 0.05 s (measured)

// A number as the .geo and .toml get it (std::to_string keeps only six decimals: 1.855e-5 would become 1.9e-5).
std::string num(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.10g", value);
    return text;
}

// The column of StabilityRun.hpp's boxGeo with its floor cut into a 3 x 3 grid of rectangles by
// extrusion (gmsh built-in kernel): the centre one is the jet, the other eight the floor wall. Hexahedra
// only (Layers + Recombine), so the .geo declares only Parameters/size.
std::string jetGeo() {
    return "SetFactory(\"Built-in\");\n"
           "size = DefineNumber[ 0.006, Name \"Parameters/size\" ];\n"
           "width = " + num(kWidth) + ";\njet = " + num(kJet) + ";\nheight = " + num(kHeight) + ";\n"
           "side = (width - jet) / 2;\n"
           "nSide = Round(side / size);\nnJet = Round(jet / size);\nnHeight = Round(height / size);\n"
           "If (nSide < 1)\n  nSide = 1;\nEndIf\nIf (nJet < 1)\n  nJet = 1;\nEndIf\nIf (nHeight < 1)\n  nHeight = 1;\nEndIf\n"
           "Point(1) = {0, 0, 0, size};\n"
           // three segments along x, then three rows along y: a[], b[], c[] hold {top line, surface, side, side}
           // per extruded line
           "x1[] = Extrude{side, 0, 0}{ Point{1}; Layers{nSide}; };\n"
           "x2[] = Extrude{jet, 0, 0}{ Point{x1[0]}; Layers{nJet}; };\n"
           "x3[] = Extrude{side, 0, 0}{ Point{x2[0]}; Layers{nSide}; };\n"
           "a[] = Extrude{0, side, 0}{ Line{x1[1], x2[1], x3[1]}; Layers{nSide}; Recombine; };\n"
           "b[] = Extrude{0, jet, 0}{ Line{a[0], a[4], a[8]}; Layers{nJet}; Recombine; };\n"
           "c[] = Extrude{0, side, 0}{ Line{b[0], b[4], b[8]}; Layers{nSide}; Recombine; };\n"
           "floor[] = {a[1], a[5], a[9], b[1], b[9], c[1], c[5], c[9]};\n"
           // each extruded quadrangle gives {top, volume, 4 sides}
           "column[] = Extrude{0, 0, height}{ Surface{floor[], b[5]}; Layers{nHeight}; Recombine; };\n"
           "top[] = {};\nvolumes[] = {};\n"
           "For i In {0:8}\n  top[] += column[6 * i];\n  volumes[] += column[6 * i + 1];\nEndFor\n"
           // the side walls: the outer boundary of the nine columns without floor, jet and top
           "walls[] = Abs(CombinedBoundary{ Volume{volumes[]}; });\n"
           "walls[] -= {floor[], b[5], top[]};\n"
           "Physical Surface(\"jet\") = {b[5]};\nPhysical Surface(\"floor\") = {floor[]};\n"
           "Physical Surface(\"outlet\") = {top[]};\nPhysical Surface(\"walls\") = {walls[]};\n"
           "Physical Volume(\"bed\") = {volumes[]};\n";
}

// The contact set of cases/rect_bed (the paper's glass: e = 0.97, C_fs = 0.15, C_fr = 0.001, E = 1e7 Pa,
// PBCG-L3), the gas step 0.1 ms (a Courant number of 0.5 at 30 m/s in 6 mm cells).
std::string jetCase() {
    return "[case]\ngravity = [0, 0, -9.81]\n"
           "[mesh]\nfile = \"jet.geo\"\nsize = " + num(kCell) + "\n"
           "[boundary.jet]\ntype = \"velocity_inlet\"\nnormal_velocity = " + num(kJetVelocity) + "\n"
           "[boundary.floor]\ntype = \"wall\"\n"
           "[boundary.outlet]\ntype = \"pressure_outlet\"\n"
           "[boundary.walls]\ntype = \"wall\"\n"
           "[particles]\ndensity = " + num(kRhoP) + "\ndiameter = " + num(kD0) + "\n"
           "count = " + std::to_string(kParcels) + "\ncount_of = \"parcels\"\n"
           "fill = \"box [0, 0, 0] [" + num(kWidth) + ", " + num(kWidth) + ", 0.1]\"\n"
           "fill_pattern = \"lattice\"\nfill_solids_fraction = " + num(kFillFraction) + "\n"
           "contact = \"hertz_mindlin\"\nyoungs_modulus = 1e7\npoisson_ratio = 0.3\nrestitution = 0.97\n"
           "friction = 0.15\nrolling_friction = 0.001\n"
           "[coarse_graining]\nscale_factor = " + num(kScale) + "\ncontact_scaling = \"l3\"\n"
           "[gas]\ndensity = " + num(kRhoG) + "\nviscosity = " + num(kMu) + "\ndt = 1e-4\n"
           "[coupling]\ndrag = \"gidaspow\"\n"
           "[time]\nend = " + num(kEnd) + "\n";
}

// U_mf of the primary particles, Wen & Yu (1966): Re_mf = sqrt(33.7² + 0.0408 Ar) − 33.7.
double minimumFluidizationVelocity() {
    const double ar = kD0 * kD0 * kD0 * kRhoG * (kRhoP - kRhoG) * kG / (kMu * kMu);
    return (std::sqrt(33.7 * 33.7 + 0.0408 * ar) - 33.7) * kMu / (kRhoG * kD0);
}

// Minimum spouting velocity (superficial, over the column section), Mathur & Gishler (1955), AIChE J. 1,
// 157: U_ms = (d/D_c) (D_i/D_c)^(1/3) sqrt(2 g H (ρ_p − ρ_g)/ρ_g), here with the diameters of the circles
// of the same areas as the square column and jet (a design estimate: the correlation is for conical
// bases and wider columns).
double minimumSpoutingVelocity(double bedHeight) {
    const double column = kWidth * std::sqrt(4.0 / std::numbers::pi), inlet = kJet * std::sqrt(4.0 / std::numbers::pi);
    return kD0 / column * std::cbrt(inlet / column) * std::sqrt(2.0 * kG * bedHeight * (kRhoP - kRhoG) / kRhoG);
}

std::span<const double> field(const std::vector<graph::SimulationState::OutputField>& fields, const std::string& name) {
    for (const auto& f : fields)
        if (f.name == name && f.real) return f.real();
    return {};
}

// What the test measures of its own case, per step.
struct JetWatch {
    double bedTop = 0.0;             // [m] top of the highest parcel after insertion
    double bedHeight = 0.0;          // [m] Jurtz et al. Eq. 7 mean bed height after insertion
    double bedVoidage = 0.0;         // Eq. 7 bed voidage after insertion
    double initialCellVoidage = 0.0; // mean voidage of the cell layers below the bed's top layer, first step
    double initialPotential = 0.0;   // [J] Σ m g z of the parcels after insertion
    double jetArea = 0.0;            // [m²] of the "jet" patch
    double supplied = 0.0;           // [J] net boundary work of the gas so far
    double worstExcess = -1e300;     // [J] max over steps of (parcels' KE + PE gain) − supplied
    double worstShare = 0.0;         // max over steps of gain / supplied
    double maxSpoutVoidage = 0.0;    // largest mean voidage of the cells above the jet inside the initial bed
    double maxUpwardSpeed = 0.0;     // [m/s] largest upward speed of a parcel above the jet square
    double maxTop = 0.0;             // [m] highest parcel top over the run
    double finalAnnulusVoidage = 0.0;// mean voidage of the annulus cells (below) at the end
    double lastPower = 0.0, lastTime = 0.0;
};

void observe(const graph::SimulationState& s, JetWatch& j) {
    const mesh::Mesh& mesh = *s.mesh;
    const auto x = s.parcelPositions();
    const auto v = field(s.parcelFields, "velocity");
    const auto m = field(s.parcelFields, "mass");
    const auto diameter = field(s.parcelFields, "diameter");
    const auto eps = field(s.cellFields, "voidage");
    const auto u = field(s.cellFields, "gas_velocity");
    const auto p = field(s.cellFields, "pressure");
    const double centre = 0.5 * kWidth;
    auto aboveJet = [&](double px, double py, double margin) {
        return std::abs(px - centre) < 0.5 * kJet + margin && std::abs(py - centre) < 0.5 * kJet + margin;
    };
    const std::size_t n = x.size() / 3;
    double potential = 0.0;
    for (std::size_t i = 0; i < n; ++i) potential += m[i] * kG * x[3 * i + 2];
    // The gas's net boundary power: the total head p_rgh + ½ ρ_g |u|² (p_rgh = p − ρ_g g·x, so the
    // hydrostatic head does no net work) of each jet and outlet face's cell (the velocity inlet's pressure
    // is zero-gradient) times its volume flux, U_jet at the jet and the cell's u·n at the outlet, as
    // coupling.energy_budget accounts it.
    auto head = [&](mesh::Index c) {
        const double speed2 = u[3 * c] * u[3 * c] + u[3 * c + 1] * u[3 * c + 1] + u[3 * c + 2] * u[3 * c + 2];
        return p[c] + kRhoG * kG * mesh.cellCentres[c].z() + 0.5 * kRhoG * speed2;
    };
    double power = 0.0;
    const auto& jet = mesh.patches[mesh.findPatch("jet")];
    for (mesh::Index f = jet.start; f < jet.start + jet.size; ++f) power += head(mesh.owner[f]) * kJetVelocity * mesh.faceAreas[f].norm();
    const auto& outlet = mesh.patches[mesh.findPatch("outlet")];
    for (mesh::Index f = outlet.start; f < outlet.start + outlet.size; ++f) {
        const mesh::Index c = mesh.owner[f];
        power -= head(c) * (u[3 * c] * mesh.faceAreas[f].x() + u[3 * c + 1] * mesh.faceAreas[f].y() + u[3 * c + 2] * mesh.faceAreas[f].z());
    }
    if (s.step == 0) {
        for (std::size_t i = 0; i < n; ++i) j.bedTop = std::max(j.bedTop, x[3 * i + 2] + 0.5 * diameter[i]);
        j.initialPotential = potential;
        j.bedHeight = stability::summaryValue(s, "bed.final_height_m");
        j.bedVoidage = stability::summaryValue(s, "bed.final_voidage");
        j.jetArea = mesh.patchArea(mesh.findPatch("jet"));
        j.lastPower = power;
        j.lastTime = s.time;
        return;   // the coupling publishes the voidage after the first step
    }
    // The work over the step just taken (trapezoidal rule) against the parcels' energy gain.
    j.supplied += 0.5 * (power + j.lastPower) * (s.time - j.lastTime);
    j.lastPower = power;
    j.lastTime = s.time;
    const double gain = stability::summaryValue(s, "dem.kinetic_energy_j") + potential - j.initialPotential;
    j.worstExcess = std::max(j.worstExcess, gain - j.supplied);
    if (j.supplied > 0.0) j.worstShare = std::max(j.worstShare, gain / j.supplied);

    // Cells: the spout (above the jet square, inside the initial bed) and the annulus (neither next to a
    // wall nor in the ring of cells around the jet, in the layers below the bed's top layer).
    double spout = 0.0, annulus = 0.0, bed = 0.0;
    long nSpout = 0, nAnnulus = 0, nBed = 0;
    for (mesh::Index c = 0; c < mesh.nCells(); ++c) {
        const auto& cc = mesh.cellCentres[c];
        if (cc.z() < j.bedTop && aboveJet(cc.x(), cc.y(), 0.0)) { spout += eps[c]; ++nSpout; }
        if (cc.z() > j.bedTop - kCell) continue;
        bed += eps[c];
        ++nBed;
        const bool wallCell = std::min({cc.x(), cc.y(), kWidth - cc.x(), kWidth - cc.y()}) < kCell;
        if (!wallCell && !aboveJet(cc.x(), cc.y(), kCell)) { annulus += eps[c]; ++nAnnulus; }
    }
    if (s.step == 1) j.initialCellVoidage = bed / nBed;
    j.maxSpoutVoidage = std::max(j.maxSpoutVoidage, spout / nSpout);
    j.finalAnnulusVoidage = annulus / nAnnulus;
    for (std::size_t i = 0; i < n; ++i) {
        j.maxTop = std::max(j.maxTop, x[3 * i + 2] + 0.5 * diameter[i]);
        if (aboveJet(x[3 * i], x[3 * i + 1], 0.5 * diameter[i])) j.maxUpwardSpeed = std::max(j.maxUpwardSpeed, v[3 * i + 2]);
    }
}

} // namespace

TEST(JetInPackedBed, CentralJetSpoutsThroughThePackedBedAndStaysBounded) {
    tbb::global_control oneThread(tbb::global_control::max_allowed_parallelism, 1);   // the budget is one core
    const fs::path dir = cgdem::test::testFolder() / "jet_in_packed_bed";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "jet.geo") << jetGeo();
    std::ofstream(dir / "case.toml") << jetCase();

    JetWatch j;
    const auto w = stability::run(dir, {}, [&](const graph::SimulationState& s) { observe(s, j); });

    const double umf = minimumFluidizationVelocity();
    const double superficial = kJetVelocity * j.jetArea / (kWidth * kWidth);
    const double ums = minimumSpoutingVelocity(j.bedHeight);
    std::printf("jet %.3g m2 at %.3g m/s = %.1f U_mf (U_mf %.3f m/s, Wen & Yu); superficial %.3f m/s = %.2f U_mf, "
                "U_ms %.3f m/s (Mathur & Gishler)\n",
                j.jetArea, kJetVelocity, kJetVelocity / umf, umf, superficial, superficial / umf, ums);
    std::printf("initial bed: top %.4f m, h_p %.4f m, voidage %.4f (Eq. 7), mean cell voidage %.4f; spout voidage max %.3f, "
                "annulus voidage at the end %.3f, max upward speed above the jet %.3f m/s, highest parcel %.4f m\n",
                j.bedTop, j.bedHeight, j.bedVoidage, j.initialCellVoidage, j.maxSpoutVoidage, j.finalAnnulusVoidage,
                j.maxUpwardSpeed, j.maxTop);
    std::printf("energy: max KE %.3g J; the parcels' KE + PE gain minus the gas's boundary work at most %.3g J "
                "(%.3g J brought in by the end; worst gain / work %.3f)\n",
                w.maxKineticEnergy, j.worstExcess, j.supplied, j.worstShare);

    // Speed bound: a free fall over the column height plus the fastest gas the jet can make, its flow
    // through its own square at the voidage floor (drag pulls a parcel towards the gas, never past it).
    // Measured: 1.99–2.13 m/s in the fountain (insertion seeds 1–4), against 58.9 m/s.
    expectStable(w, kMinVoidage, std::sqrt(2.0 * kG * kHeight) + kJetVelocity / kMinVoidage);
    EXPECT_EQ(w.inserted, kParcels);
    EXPECT_EQ(w.exited, 0) << "the fountain stays far below the 0.15 m outlet within 0.1 s";
    // Energy: drag, contacts and viscosity only dissipate, so the parcels' kinetic plus potential energy
    // can rise by no more than the work the gas brought in through the jet and the outlet (mechanical
    // energy balance of the mixture, Gidaspow 1994, "Multiphase Flow and Fluidization", Ch. 1), at every
    // step. Measured: at most 0.06 of it (most of the jet's work is dissipated in the spout, as it must
    // be); a blow-up makes energy. (coupling.energy_budget checks the same with twice the work plus a
    // tenth of the bed's weight times the column height.)
    EXPECT_GT(j.supplied, 0.0);
    EXPECT_LE(j.worstExcess, 0.0);

    // The case is what it claims.
    // A strong jet: all of the gas enters through the 12 mm square, at many times U_mf; the superficial
    // velocity over the section lies above Mathur & Gishler's minimum spouting velocity, so the jet can
    // break through this bed.
    EXPECT_NEAR(j.jetArea, kJet * kJet, 1e-12);
    EXPECT_GT(kJetVelocity / umf, 10.0);
    EXPECT_GT(superficial, ums);
    // A packed bed at the start: the whole bed's voidage (Eq. 7) and the mean cell voidage of the bed
    // layers below its top layer in 0.36–0.40 (the floor of the cells' voidage is 0.35). Measured: 0.388
    // and 0.378.
    EXPECT_GE(j.bedVoidage, 0.36);
    EXPECT_LE(j.bedVoidage, 0.40);
    EXPECT_GE(j.initialCellVoidage, 0.35);
    EXPECT_LE(j.initialCellVoidage, 0.40);
    // The jet opens a spout: the cells above the jet inside the initial bed empty (measured: their mean
    // voidage reaches 0.993–1.0 for seeds 1–4). Below the spouting velocity the jet only opens a cavity
    // at the orifice: the same run at 8 m/s (0.8 of the U_ms estimate) reaches 0.49, at 12 m/s (1.2 U_ms,
    // slower to break through) 0.87 within the 0.1 s.
    EXPECT_GT(j.maxSpoutVoidage, 0.9);
    // and carries parcels up out of the bed: measured 1.99–2.12 m/s upwards above the jet and a fountain
    // whose top rises to 0.081–0.090 m, 2.5–2.8 times the bed's top at 0.032 m (at 8 m/s: 0.59 m/s and
    // 0.035 m, at 12 m/s: 1.24 m/s and 0.046 m).
    EXPECT_GT(j.maxUpwardSpeed, 1.0);
    EXPECT_GT(j.maxTop, j.bedTop + 0.02);
    // while the annulus stays a packed bed, as in a spouted bed (Mathur & Epstein 1974): its mean voidage
    // at the end below 0.45, the loose end of packed glass beds (measured 0.408–0.415; 0.38 and 0.37 at 8
    // and 12 m/s); a fluidized annulus would be above ε_mf ≈ 0.42–0.45 and rising.
    EXPECT_LT(j.finalAnnulusVoidage, 0.45);
}
