#include "io/ConfigSchema.hpp"

#include "engine/coupling/DragLaw.hpp"
#include "engine/coupling/EmmsCorrection.hpp"
#include "engine/dem/ContactModel.hpp"
#include "engine/dem/RollingModel.hpp"
#include "engine/graph/CaseParams.hpp"
#include "io/NearestName.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <regex>
#include <stdexcept>

namespace cgdem::io {
namespace {

// Small builders so that each key below reads as one declaration.
Bound above(double value) { return {value, false}; }
Bound atLeast(double value) { return {value, true}; }
Bound below(double value) { return {value, false}; }
Bound atMost(double value) { return {value, true}; }

Validator range(std::optional<Bound> lower, std::optional<Bound> upper = std::nullopt) {
    Validator validator;
    validator.lower = lower;
    validator.upper = upper;
    return validator;
}
Validator positive() { return range(above(0.0)); }
Validator nonNegative() { return range(atLeast(0.0)); }
Validator oneOf(std::vector<std::string> choices) {
    Validator validator;
    validator.choices = std::move(choices);
    return validator;
}
// The names of an enum choice's table (engine/graph/CaseParams.hpp), in its order.
template <NamedChoice E>
Validator oneOf() {
    return oneOf(choiceNames<E>());
}
// The names a model registry holds (engine/dem/ModelRegistry.hpp), sorted, after `extra` (e.g. "none").
template <class Registry>
Validator registered(std::vector<std::string> extra = {}) {
    for (std::string& name : Registry::instance().names()) extra.push_back(std::move(name));
    return oneOf(std::move(extra));
}

using config::key;
using config::required;

Condition when(std::string keyName, std::vector<std::string> values) { return {std::move(keyName), std::move(values)}; }
// A condition on an enum choice, by its values: whenIs("type", BoundaryType::Wall, ...).
template <NamedChoice E, std::same_as<E>... More>
Condition whenIs(std::string keyName, E value, More... more) {
    return when(std::move(keyName), {std::string(nameOf(value)), std::string(nameOf(more))...});
}
template <NamedChoice E>
ConfigValue defaultOf(E value) { return std::string(nameOf(value)); }

const std::string number = R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)";
const std::string point = R"(\[\s*)" + number + R"(\s*,\s*)" + number + R"(\s*,\s*)" + number + R"(\s*\])";

// Insertion regions the particle inserter understands; checked here so a typo stops at start-up.
std::optional<std::string> checkFill(const std::string& text) {
    static const std::regex box(R"(\s*box\s*)" + point + R"(\s*)" + point + R"(\s*)");
    static const std::regex belowHeight(R"(\s*below\s+)" + number + R"(\s*)");
    if (std::regex_match(text, box) || std::regex_match(text, belowHeight)) return std::nullopt;
    return "expected \"box [x0,y0,z0] [x1,y1,z1]\" or \"below <height>\"";
}

std::optional<std::string> checkMeshFile(const std::string& text) {
    auto endsWith = [&](const std::string& suffix) {
        return text.size() > suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    if (endsWith(".geo") || endsWith(".msh")) return std::nullopt;
    return "expected a .geo or .msh file";
}

std::optional<std::string> checkNonEmpty(const std::string& text) {
    if (text.empty()) return "expected a non-empty name";
    return std::nullopt;
}

using config::textCheck;

using VT = ValueType;
using Vec3 = std::array<double, 3>;

std::vector<SectionSchema> buildSchema() {
    std::vector<SectionSchema> sections;

    sections.push_back({"case", SectionKind::Table, false, "Case identity.",
        {key("name", VT::String, std::nullopt, textCheck(checkNonEmpty, "non-empty"), "",
             "Case name used for the output folder; default: the case folder's name."),
         key("gravity", VT::Vector3, std::array<double, 3>{0.0, 0.0, -9.81}, {}, "m/s2", "Gravitational acceleration.")}, std::nullopt});

    sections.push_back({"mesh", SectionKind::Table, true, "The gmsh mesh; its physical surface groups name the boundaries.",
        {required(key("file", VT::String, std::nullopt, textCheck(checkMeshFile, "*.geo or *.msh"), "",
                      "Mesh file, relative to the case folder: .geo (meshed at start-up) or .msh.")),
         key("size", VT::Float, 0.0, nonNegative(), "m", "Target cell size for .geo meshing; 0 = the .geo's own sizes."),
         key("elements", VT::String, defaultOf(MeshElements::Auto), oneOf<MeshElements>(), "",
             "Element kind for .geo meshing."),
         key("renumber", VT::Boolean, false, {}, "", "Reorder cells for memory locality (RCM on the cell graph).")},
        std::nullopt});

    // Every boundary but an outlet is solid for parcels and may carry its parcel-wall material.
    const auto solid = whenIs("type", BoundaryType::VelocityInlet, BoundaryType::MassFlowInlet, BoundaryType::Wall,
                              BoundaryType::SlipWall);
    sections.push_back({"boundary", SectionKind::NamedTables, false,
        "[boundary.<group>]: the condition on the mesh's physical surface group <group>.",
        {required(key("type", VT::String, std::nullopt, oneOf<BoundaryType>(), "", "Boundary condition.")),
         key("velocity", VT::Vector3, std::nullopt, {}, "m/s",
             "velocity_inlet: superficial gas velocity vector (give this or normal_velocity).",
             whenIs("type", BoundaryType::VelocityInlet)),
         key("normal_velocity", VT::Float, std::nullopt, {}, "m/s",
             "velocity_inlet: superficial velocity into the domain (give this or velocity).",
             whenIs("type", BoundaryType::VelocityInlet)),
         required(key("mass_flow", VT::Float, std::nullopt, nonNegative(), "kg/s", "mass_flow_inlet: gas mass flow.",
                      whenIs("type", BoundaryType::MassFlowInlet))),
         key("pressure", VT::Float, 0.0, {}, "Pa", "pressure_outlet: gauge pressure, static on outflow; on backflow the total pressure of the ambient at rest (p + ½ ρ u_n²).", whenIs("type", BoundaryType::PressureOutlet)),
         key("youngs_modulus", VT::Float, std::nullopt, positive(), "Pa",
             "Parcel-wall contact: Young's modulus of the wall material (default: the particles'); "
             "1/Y* = (1 - nu_p^2)/Y_p + (1 - nu_w^2)/Y_w.", solid),
         key("poisson_ratio", VT::Float, std::nullopt, range(above(-1.0), below(0.5)), "-",
             "Parcel-wall contact: Poisson ratio of the wall material (default: the particles').", solid),
         key("restitution", VT::Float, std::nullopt, range(above(0.0), atMost(1.0)), "-",
             "Parcel-wall contact: coefficient of restitution (default: the particles'; scaled like it under "
             "the restitution contact scalings).", solid),
         key("friction", VT::Float, std::nullopt, nonNegative(), "-",
             "Parcel-wall contact: sliding friction coefficient (default: the particles').", solid),
         key("rolling_friction", VT::Float, std::nullopt, nonNegative(), "-",
             "Parcel-wall contact: rolling friction (default: the particles'; > 0 needs particles.rotation).", solid)},
        std::nullopt});

    sections.push_back({"gas", SectionKind::Table, false, "Gas phase; absent = no gas (pure DEM).",
        {key("density", VT::Float, 1.184, positive(), "kg/m3", "Gas density."),
         key("viscosity", VT::Float, 1.855e-5, positive(), "Pa s", "Dynamic viscosity."),
         key("dt", VT::Float, 5e-5, positive(), "s",
             "Gas time step. Refused when the inlet Courant number (superficial inlet speed x dt / the mean "
             "cell size) exceeds 1, unless force_dt; a run warns when a cell's Courant number exceeds 2.5 "
             "(README, Plausibility checks)."),
         key("force_dt", VT::Boolean, false, {}, "", "Accept a gas dt whose inlet Courant number exceeds 1."),
         key("turbulence", VT::String, defaultOf(TurbulenceModel::Laminar), oneOf<TurbulenceModel>(), "",
             "Turbulence model: laminar (no turbulence fields), or the realizable k-epsilon model of Shih et al. (1995) in volume-averaged form with standard wall functions (Launder and Spalding 1974) on walls: wall-adjacent cell centres best at 30 < y+ < 200 (below y+ = 11.225 the wall shear is laminar). Adds the k, dissipation and turbulent_viscosity fields."),
         key("turbulence_intensity", VT::Float, 0.05, range(above(0.0), atMost(1.0)), "-",
             "realizable_k_epsilon: turbulence intensity I = u'/|u| at inlets (and outlet backflow): k = 1.5 (I |u|)^2.",
             whenIs("turbulence", TurbulenceModel::RealizableKEpsilon)),
         key("turbulence_length_scale", VT::Float, 0.01, positive(), "m",
             "realizable_k_epsilon: turbulence length scale l at inlets, dissipation = 0.09^0.75 k^1.5 / l; about 0.07 times the inlet hydraulic diameter.",
             whenIs("turbulence", TurbulenceModel::RealizableKEpsilon)),
         key("momentum_model", VT::String, defaultOf(MomentumModel::A), oneOf<MomentumModel>(), "",
             "Volume-averaged momentum form (A: Zhou et al. 2010, set II, -eps grad p in the gas; B: -grad p)."),
         key("voidage", VT::Float, 1.0, range(above(0.0), atMost(1.0)), "",
             "Prescribed uniform voidage of a gas-only run (porous zone, verification); with [particles] the coupling provides it."),
         key("convection", VT::String, defaultOf(ConvectionScheme::VanLeer), oneOf<ConvectionScheme>(), "",
             "Convection scheme: first-order upwind or the second-order van Leer TVD limiter."),
         key("gradient", VT::String, defaultOf(GradientChoice::Auto), oneOf<GradientChoice>(), "",
             "Cell gradients: linear least squares on the face neighbours, quadratic on the vertex neighbours (second order on tetrahedra and prisms), or auto (quadratic unless every cell is an orthogonal hexahedron)."),
         key("velocity_update", VT::String, defaultOf(VelocityUpdate::Auto), oneOf<VelocityUpdate>(), "",
             "Pressure part of the cell velocity: from the cell pressure gradient (the Gauss sum of the face pressures, second order on hexahedra, prisms and tetrahedra), or reconstructed from the pressure terms of the conservative face fluxes (robust where the drag coefficient jumps between cells, as at the surface of a dense bed); auto = face_flux with [particles], cell_gradient without."),
         key("time_scheme", VT::String, defaultOf(TimeScheme::Euler), oneOf<TimeScheme>(), "",
             "Time discretisation: implicit Euler or second-order backward differences."),
         key("momentum_predictor", VT::String, defaultOf(MomentumPredictor::On), oneOf<MomentumPredictor>(), "",
             "Solve the momentum equation before the PISO correctors (on), or start them from the old velocity (off). Off, or outer iterations, where the gas crosses cells much thinner than it moves in a step (Courant number of tens, as in thin prism layers) and PISO diverges."),
         key("correctors", VT::Integer, 2LL, range(atLeast(1.0), atMost(20.0)), "", "PISO pressure correctors per step."),
         key("outer_correctors", VT::Integer, 1LL, range(atLeast(1.0), atMost(1000.0)), "",
             "Outer (SIMPLE/PIMPLE) iterations per step; use with relaxation < 1."),
         key("non_orthogonal_correctors", VT::Integer, 1LL, range(atLeast(0.0), atMost(20.0)), "",
             "Extra pressure solves for the deferred non-orthogonal correction (none on a mesh without non-orthogonal faces, where there is nothing to correct)."),
         key("velocity_relaxation", VT::Float, 1.0, range(above(0.0), atMost(1.0)), "",
             "Implicit under-relaxation of the momentum equation (1 = none)."),
         key("pressure_relaxation", VT::Float, 1.0, range(above(0.0), atMost(1.0)), "",
             "Under-relaxation of the pressure between outer iterations (1 = none)."),
         key("pressure_tolerance", VT::Float, 1e-10, range(above(0.0), below(1.0)), "",
             "Relative residual at which the pressure solve stops."),
         key("pressure_reduction", VT::Float, 0.005, range(atLeast(0.0), below(1.0)), "",
             "Residual reduction at which the pressure solves before a step's last one stop (OpenFOAM's relTol): their fluxes are replaced by the next solve's. The last solve goes to pressure_tolerance; 0 solves every one to it. Larger values save little more and let an impulsive start overshoot (12.5 m/s instead of 6.3 at 0.05 in a 5 m/s duct)."),
         key("pressure_preconditioner", VT::String, defaultOf(PressurePreconditioner::Auto),
             oneOf<PressurePreconditioner>(), "",
             "Preconditioner of the pressure conjugate gradients: diagonal, block incomplete Cholesky, or the two-level aggregation cycle on METIS clusters; auto = two_level from 100 000 cells, incomplete_cholesky below.")},
        std::nullopt});

    // characteristic_velocity: with the contact laws that need one (linear_spring_dashpot).
    std::vector<std::string> withVelocity;
    for (const std::string& name : dem::ContactModelRegistry::instance().names())
        if (dem::makeContactModel(name)->needsCharacteristicVelocity()) withVelocity.push_back(name);
    const auto lsd = when("contact", withVelocity);
    const auto logNormal = whenIs("size_distribution", SizeDistributionKind::LogNormal);
    sections.push_back({"particles", SectionKind::Table, false, "Primary particles; absent = no DEM (pure CFD).",
        {key("density", VT::Float, 2500.0, positive(), "kg/m3", "Primary particle density."),
         required(key("diameter", VT::Float, std::nullopt, positive(), "m",
                      "Primary particle diameter d0; with size_distribution = \"log_normal\" its d32 or d50 (diameter_is).",
                      whenIs("size_distribution", SizeDistributionKind::Monodisperse, SizeDistributionKind::LogNormal))),
         key("size_distribution", VT::String, defaultOf(SizeDistributionKind::Monodisperse), oneOf<SizeDistributionKind>(), "",
             "Primary sizes: one diameter, a log-normal truncated at geometric_std^(+-size_cutoff) around its "
             "median, or a table of [[particles.size_class]] (sieve fractions); each parcel holds l^3 primaries of "
             "one size, drawn by number (seeded; size classes are allotted exactly, largest remainder)."),
         key("diameter_is", VT::String, defaultOf(CharacteristicDiameter::D32), oneOf<CharacteristicDiameter>(), "",
             "log_normal: what diameter is: the Sauter mean d32, or the median d50 of distribution_basis.", logNormal),
         key("distribution_basis", VT::String, defaultOf(DistributionBasis::Volume), oneOf<DistributionBasis>(), "",
             "log_normal, classes: whether the distribution (its median and truncation, or the class fractions) is "
             "by number or by volume (mass, as sieves and laser diffraction give it); sigma_g is the same for both.",
             whenIs("size_distribution", SizeDistributionKind::LogNormal, SizeDistributionKind::Classes)),
         required(key("geometric_std", VT::Float, std::nullopt, range(above(1.0)), "-",
                      "log_normal: geometric standard deviation sigma_g = exp(std of ln d).", logNormal)),
         key("size_cutoff", VT::Float, 3.0, range(above(0.0), atMost(10.0)), "-",
             "log_normal: truncation at sigma_g^(+-size_cutoff) around the median.", logNormal),
         required(key("count", VT::Integer, std::nullopt, range(atLeast(0.0)), "",
                      "Number of primary particles (or parcels, see count_of).")),
         key("count_of", VT::String, defaultOf(CountOf::Particles), oneOf<CountOf>(), "",
             "Whether count is primary particles (divided by l^3) or parcels."),
         required(key("fill", VT::String, std::nullopt, textCheck(checkFill, "box [x0,y0,z0] [x1,y1,z1] | below <z>"), "",
                      "Insertion region, coordinates in metres.")),
         key("fill_pattern", VT::String, defaultOf(FillPattern::Random), oneOf<FillPattern>(), "",
             "Placement: random sequential addition (jams near 38 % solids), or a face-centred cubic lattice "
             "filled layer by layer from the bottom of the region up (a dense initial bed, e.g. a settled one)."),
         key("fill_solids_fraction", VT::Float, 0.5, range(above(0.0), atMost(0.74)), "-",
             "lattice: solids volume fraction of the lattice (at most 0.74, touching parcels).",
             whenIs("fill_pattern", FillPattern::Lattice)),
         key("contact", VT::String, std::string("hertz_mindlin"), registered<dem::ContactModelRegistry>(), "",
             "Normal contact model."),
         key("youngs_modulus", VT::Float, 1e7, positive(), "Pa", "Young's modulus."),
         key("poisson_ratio", VT::Float, 0.3, range(above(-1.0), below(0.5)), "-", "Poisson ratio."),
         key("restitution", VT::Float, 0.9, range(above(0.0), atMost(1.0)), "-", "Coefficient of restitution."),
         key("friction", VT::Float, 0.3, nonNegative(), "-", "Sliding friction coefficient C_fs."),
         key("rolling_friction", VT::Float, 0.0, nonNegative(), "-", "Rolling friction C_fr; 0 = no rolling resistance."),
         key("rolling_model", VT::String, std::string("cdt"), registered<dem::RollingModelRegistry>(), "",
             "Rolling resistance model (type A constant directional torque, type C elastic-plastic spring-dashpot)."),
         key("rolling_damping", VT::Float, 0.3, range(atLeast(0.0), atMost(1.0)), "-",
             "epsd: viscous damping ratio eta_r of the rolling spring."),
         key("rotation", VT::Boolean, true, {}, "", "Integrate angular velocities."),
         required(key("characteristic_velocity", VT::Float, std::nullopt, positive(), "m/s",
                      "linear_spring_dashpot: characteristic impact velocity V_c for k_n.", lsd)),
         key("seed", VT::Integer, 1LL, range(atLeast(0.0), atMost(std::numeric_limits<unsigned>::max())), "",
             "Random seed of the insertion."),
         key("neighbour_skin", VT::Float, 0.25, range(above(0.0), atMost(2.0)), "-",
             "Verlet-list skin as a fraction of the parcel diameter.")},
        std::nullopt});

    sections.push_back({"particles.size_class", SectionKind::TableArray, false,
        "[[particles.size_class]]: one size class of a tabulated distribution (size_distribution = \"classes\").",
        {required(key("diameter", VT::Float, std::nullopt, positive(), "m", "Primary diameter of the class.")),
         required(key("fraction", VT::Float, std::nullopt, range(atLeast(0.0), atMost(1.0)), "-",
                      "Share of the class by distribution_basis (number or volume); the fractions sum to 1.")),
         key("scale_factor", VT::Float, std::nullopt, range(atLeast(1.0)), "-",
             "The class's own coarse-graining l (default coarse_graining.scale_factor): parcels of l d0 holding l^3 "
             "primaries each, e.g. a coarser l for the fines; parcels of different l collide with l* = R*/R0*.")},
        whenIs("size_distribution", SizeDistributionKind::Classes)});

    sections.push_back({"coarse_graining", SectionKind::Table, false, "Coarse graining of [particles] into parcels.",
        {key("scale_factor", VT::Float, 1.0, range(atLeast(1.0)), "-", "l = d_parcel / d0."),
         key("contact_scaling", VT::String, defaultOf(ContactScaling::L3), oneOf<ContactScaling>(), "",
             "Contact force scaling (Jurtz et al. 2020, Sec. 2.1; l3 is their Eq. 3; restitution: Lu & Benyahia).",
             whenIs("property_scaling", PropertyScaling::None)),
         key("property_scaling", VT::String, defaultOf(PropertyScaling::None), oneOf<PropertyScaling>(), "",
             "pi: Pi scaling (Link et al. 2009, Jurtz Eqs. 1-2) instead of force scaling: the parcels are particles of "
             "diameter l d0 and density rho_g + (rho_p - rho_g)/l in a gas of viscosity l mu, colliding and dragged "
             "as single particles of their size (Re and the drag-to-weight ratio are kept); needs [gas]."),
         key("time_step_basis", VT::String, defaultOf(TimeStepBasis::Parcel), oneOf<TimeStepBasis>(), "",
             "Diameter used in the DEM time-step criteria: parcel (PBCG) or primary particle (CG)."),
         required(key("parcel_voidage", VT::Float, std::nullopt, range(atLeast(0.0), below(1.0)), "-",
                      "Restitution scalings: voidage eps_C inside a parcel (Lu & Benyahia).",
                      whenIs("contact_scaling", ContactScaling::Restitution, ContactScaling::RestitutionL3)))},
        std::nullopt});

    const auto clusters = whenIs("smoothing", VoidageSmoothing::CellClusters);
    const auto table = when("drag_correction", {"table"});
    sections.push_back({"coupling", SectionKind::Table, false, "Gas-particle coupling; needs [gas] and [particles].",
        {key("drag", VT::String, std::string("gidaspow"), registered<coupling::DragLawRegistry>(), "", "Drag law."),
         key("drag_correction", VT::String, std::string(kNoDragCorrection), registered<coupling::EmmsRegistry>({kNoDragCorrection}), "",
             "EMMS correction H_d (Jurtz et al. 2020, Sec. 2.2): yang2003 of Yang et al. 2003, zhang2010 of Zhang "
             "et al. 2010; table = [[coupling.emms_band]] or emms_file."),
         key("voidage", VT::String, defaultOf(VoidageModel::Centroid), oneOf<VoidageModel>(), "", "Voidage model."),
         key("smoothing", VT::String, defaultOf(VoidageSmoothing::None), oneOf<VoidageSmoothing>(), "",
             "Voidage smoothing."),
         key("gas_velocity_at_parcel", VT::String, defaultOf(GasVelocityAtParcel::Cell), oneOf<GasVelocityAtParcel>(), "",
             "Gas velocity the drag sees at a parcel: its cell value, or reconstructed with the cell gradient "
             "(clipped to the neighbour range)."),
         key("scheme", VT::String, defaultOf(CouplingScheme::Concurrent), oneOf<CouplingScheme>(), "",
             "Order of a coupling step: DEM and gas advance concurrently from state n (the parcels see the gas "
             "of step n), or the gas first and the parcels then with its new velocity, the gas taking the "
             "parcels' response into its exchange coefficient (partial elimination; momentum exchanged "
             "consistently in dense, stiff cells)."),
         key("voidage_rate", VT::String, defaultOf(VoidageRate::Positions), oneOf<VoidageRate>(), "",
             "d(voidage)/dt of the gas continuity: the change of the voidage from the parcels' positions between "
             "steps, or the divergence of the parcels' volume flux (no displacement pulse when a parcel crosses a "
             "face; for parcels that are a sizeable fraction of a cell)."),
         key("cluster_size", VT::Float, 0.0, nonNegative(), "m",
             "cell_clusters: cluster edge length; 0 = use cluster_cells.", clusters),
         key("cluster_cells", VT::Integer, 8LL, range(atLeast(1.0), atMost(std::numeric_limits<int>::max())), "", "cell_clusters: cells per cluster.", clusters),
         required(key("bandwidth", VT::Float, std::nullopt, positive(), "m",
                      "diffusion: Gaussian bandwidth b = sqrt(4 D T).", whenIs("smoothing", VoidageSmoothing::Diffusion))),
         // 0.35 sits just under random close packing (0.36) so packed beds are untouched while a
         // locally over-counted cell (centroid voidage can go negative) cannot stall the drag law.
         key("min_voidage", VT::Float, 0.35, range(above(0.0), below(1.0)), "-", "Clamp floor for the voidage."),
         key("emms_scale", VT::Float, 1.0, positive(), "-", "table: the scale s of H_d = A (Re + B)^C / s.", table),
         key("emms_file", VT::String, std::nullopt, textCheck(checkNonEmpty, "non-empty"), "",
             "table: CSV of H_d(eps) or H_d(eps, Re), case-relative (instead of emms_band).", table)},
        std::nullopt});

    sections.push_back({"coupling.emms_band", SectionKind::TableArray, false,
        "[[coupling.emms_band]]: one voidage band of H_d = A (Re + B)^C / s, A, B, C cubic in eps.",
        {required(key("voidage_min", VT::Float, std::nullopt, range(atLeast(0.0), atMost(1.0)), "-", "Band start.")),
         required(key("voidage_max", VT::Float, std::nullopt, range(atLeast(0.0), atMost(1.0)), "-", "Band end.")),
         required(key("a", VT::Cubic, std::nullopt, {}, "-", "Coefficients of A, constant term first.")),
         required(key("b", VT::Cubic, std::nullopt, {}, "-", "Coefficients of B, constant term first.")),
         required(key("c", VT::Cubic, std::nullopt, {}, "-", "Coefficients of C, constant term first."))},
        table});

    sections.push_back({"time", SectionKind::Table, false, "Time span and steps.",
        {key("end", VT::Float, 1.0, positive(), "s", "Simulated end time."),
         key("dem_dt", VT::FloatOrAuto, std::string("auto"), positive(), "s",
             "DEM time step, or \"auto\" (0.2 of the Rayleigh time)."),
         key("force_dt", VT::Boolean, false, {}, "", "Accept a dem_dt above 0.3 of the Rayleigh time.")},
        std::nullopt});

    sections.push_back({"output", SectionKind::Table, false, "Output.",
        {key("vtk_interval", VT::Float, 0.05, nonNegative(), "s", "VTK output interval; 0 = only the final state."),
         key("statistics_from", VT::Float, 0.0, nonNegative(), "s", "Start of the statistics window."),
         key("probe_interval", VT::Float, 0.0, nonNegative(), "s",
             "Interval of the probes.csv rows and statistics samples; 0 = every coupling step."),
         key("checkpoint_interval", VT::Float, 0.0, nonNegative(), "s",
             "Interval of checkpoints (alternating checkpoint_a.bin / checkpoint_b.bin); 0 = only on SIGINT/SIGTERM."),
         key("profile_bins", VT::Integer, 0LL, range(atLeast(0.0), atMost(1e6)), "-",
             "Bins of the axial voidage profile; 0 = the mesh's own z resolution (height / mean cell height)."),
         key("vtk_encoding", VT::String, defaultOf(VtkEncoding::Inline), oneOf<VtkEncoding>(), "",
             "How .vtu/.vtp files hold their zlib-compressed arrays: inline base64 (well-formed XML, opens in "
             "every ParaView), or raw appended after the XML (smaller, faster to write, but ParaView 5.11 on a "
             "current Debian 12 refuses it: its expat reads into the raw bytes).")},
        std::nullopt});

    sections.push_back({"output.probe", SectionKind::TableArray, false, "[[output.probe]]: a pressure tap.",
        {required(key("name", VT::String, std::nullopt, textCheck(checkNonEmpty, "non-empty"), "", "Unique name.")),
         required(key("point", VT::Vector3, std::nullopt, {}, "m", "Location."))},
        std::nullopt});

    sections.push_back({"output.pressure_drop", SectionKind::TableArray, false,
        "[[output.pressure_drop]]: p(from) - p(to) between two probes.",
        {required(key("name", VT::String, std::nullopt, textCheck(checkNonEmpty, "non-empty"), "", "Unique name.")),
         required(key("from", VT::String, std::nullopt, {}, "", "Name of a probe.")),
         required(key("to", VT::String, std::nullopt, {}, "", "Name of a probe."))},
        std::nullopt});

    return sections;
}

std::string formatNumber(double value) { return fmt::format("{}", value); }

} // namespace

const std::vector<SectionSchema>& configSchema() {
    static const std::vector<SectionSchema> schema = [] {
        std::vector<SectionSchema> sections = buildSchema();
        // The sections effects declare for their own keys (engine/graph/ConfigKeys.hpp), after the built-in ones.
        // Sorted by path: static initialisation runs the registrations in an order the link decides.
        std::vector<SectionSchema> own = config::SectionRegistry::instance().sections();
        std::sort(own.begin(), own.end(), [](const SectionSchema& a, const SectionSchema& b) { return a.path < b.path; });
        for (const SectionSchema& section : own) {
            if (std::any_of(sections.begin(), sections.end(), [&](const SectionSchema& s) { return s.path == section.path; }))
                throw std::logic_error("config section [" + section.path + "] of an effect is also a built-in section");
            sections.push_back(section);
        }
        return sections;
    }();
    return schema;
}

const SectionSchema* findSection(const std::string& path) {
    for (const auto& section : configSchema())
        if (section.path == path) return &section;
    return nullptr;
}

const KeySchema* findKey(const SectionSchema& section, const std::string& name) {
    for (const auto& key : section.keys)
        if (key.name == name) return &key;
    return nullptr;
}

std::vector<const SectionSchema*> childSections(const std::string& path) {
    std::vector<const SectionSchema*> children;
    const std::string prefix = path.empty() ? "" : path + ".";
    for (const auto& section : configSchema()) {
        if (section.path.compare(0, prefix.size(), prefix) != 0) continue;
        if (section.path.find('.', prefix.size()) == std::string::npos) children.push_back(&section);
    }
    return children;
}

std::string describeType(ValueType type) {
    switch (type) {
    case ValueType::Float: return "a finite float";
    case ValueType::Integer: return "an integer";
    case ValueType::Boolean: return "a boolean";
    case ValueType::String: return "a string";
    case ValueType::Vector3: return "an array of 3 numbers";
    case ValueType::Cubic: return "an array of 4 numbers";
    case ValueType::FloatOrAuto: return "a float or \"auto\"";
    }
    return "?";
}

std::string describeRule(const KeySchema& key) {
    const Validator& validator = key.validator;
    if (!validator.choices.empty()) return fmt::format("one of \"{}\"", fmt::join(validator.choices, "\", \""));
    if (validator.text) return validator.textRule;
    std::string rule;
    if (validator.lower) rule += formatNumber(validator.lower->value) + (validator.lower->inclusive ? " <= " : " < ");
    if (validator.lower || validator.upper) rule += key.name;
    if (validator.upper) rule += (validator.upper->inclusive ? " <= " : " < ") + formatNumber(validator.upper->value);
    return rule;
}

std::optional<std::string> validationError(const KeySchema& key, const ConfigValue& value) {
    const Validator& validator = key.validator;
    if (const auto* text = std::get_if<std::string>(&value)) {
        if (key.type == ValueType::FloatOrAuto) return std::nullopt;  // "auto", checked by the reader's type pass
        if (!validator.choices.empty() &&
            std::find(validator.choices.begin(), validator.choices.end(), *text) == validator.choices.end())
        {
            const auto nearest = nearestName(*text, validator.choices);
            return fmt::format("unknown name \"{}\"{}; valid: \"{}\"", *text,
                               nearest ? fmt::format(" (did you mean \"{}\"?)", *nearest) : "",
                               fmt::join(validator.choices, "\", \""));
        }
        if (validator.text) return validator.text(*text);
        return std::nullopt;
    }
    double number = 0.0;
    if (const auto* real = std::get_if<double>(&value)) number = *real;
    else if (const auto* integer = std::get_if<long long>(&value)) number = static_cast<double>(*integer);
    else return std::nullopt;  // booleans and arrays carry no range
    const bool lowOk = !validator.lower || (validator.lower->inclusive ? number >= validator.lower->value
                                                                         : number > validator.lower->value);
    const bool highOk = !validator.upper || (validator.upper->inclusive ? number <= validator.upper->value
                                                                          : number < validator.upper->value);
    if (lowOk && highOk) return std::nullopt;
    const std::string unit = key.unit.empty() || key.unit == "-" ? "" : " [" + key.unit + "]";
    return fmt::format("out of range: expected {}{}", describeRule(key), unit);
}

std::string formatValue(const ConfigValue& value) {
    struct Formatter {
        std::string operator()(double number) const { return formatNumber(number); }
        std::string operator()(long long number) const { return std::to_string(number); }
        std::string operator()(bool flag) const { return flag ? "true" : "false"; }
        std::string operator()(const std::string& text) const { return "\"" + text + "\""; }
        std::string operator()(const std::array<double, 3>& v) const { return fmt::format("[{}]", fmt::join(v, ", ")); }
        std::string operator()(const std::array<double, 4>& v) const { return fmt::format("[{}]", fmt::join(v, ", ")); }
    };
    return std::visit(Formatter{}, value);
}

std::string describeSchema() {
    std::string text;
    for (const auto& section : configSchema()) {
        const std::string header = section.kind == SectionKind::TableArray ? "[[" + section.path + "]]"
                                   : section.kind == SectionKind::NamedTables ? "[" + section.path + ".<name>]"
                                                                              : "[" + section.path + "]";
        text += fmt::format("{}{}  {}\n", header, section.required ? " (required)" : "", section.help);
        for (const auto& key : section.keys) {
            const std::string value = key.required ? "required"
                                      : key.defaultValue ? "default " + formatValue(*key.defaultValue)
                                                         : "optional";
            const std::string rule = describeRule(key);
            const std::string condition = key.appliesWhen ? fmt::format(" (only with {} = \"{}\")", key.appliesWhen->key,
                                                                        fmt::join(key.appliesWhen->values, "\"|\""))
                                                          : "";
            text += fmt::format("  {:<24} {}, {}{}{}{}  {}\n", key.name, describeType(key.type), value,
                                rule.empty() ? "" : ", " + rule, key.unit.empty() ? "" : " [" + key.unit + "]",
                                condition, key.help);
        }
    }
    return text;
}

} // namespace cgdem::io
