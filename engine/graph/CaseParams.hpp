#pragma once
// Typed parameters of a case, one struct per config section (Lethe-style). io/Config fills them from
// case.toml through the schema in io/ConfigSchema.cpp, which holds every key's default, validator and
// help text; the engine only ever sees these structs. Optional sections are std::optional: an absent
// section means the effect is off and its graph nodes and arrays do not exist.
//
// Model choices. A key whose value names a model of a run-time registry (engine/dem/ModelRegistry.hpp:
// particles.contact, particles.rolling_model, coupling.drag, coupling.drag_correction) stays a string here,
// the registered name, which the subsystem resolves to its model object; the schema offers the registry's
// names. Every other choice is an enum class below with ONE name table next to it (choiceTable), which the
// schema's list of valid names, the config reader (name -> value) and resolvedToml (value -> name) share:
// the engine never sees, nor compares, a choice's name.
#include <array>
#include <concepts>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "engine/graph/ConfigKeys.hpp"

namespace cgdem {

using Vector3 = std::array<double, 3>;

// One row of a choice's name table: the value and its config name.
template <class E>
struct Choice {
    E value;
    std::string_view name;
};

// An enum with a name table: `constexpr std::array<Choice<E>, N> choiceTable(E)` next to it (found by ADL).
template <class E>
concept NamedChoice = std::is_enum_v<E> && requires(E value) { choiceTable(value).size(); };

// The config name of a value ("" for a value outside its table, which no reader makes).
template <NamedChoice E>
constexpr std::string_view nameOf(E value) {
    for (const Choice<E>& choice : choiceTable(value))
        if (choice.value == value) return choice.name;
    return {};
}
// The value of a config name, or none for a name outside the table.
template <NamedChoice E>
constexpr std::optional<E> choiceOf(std::string_view name) {
    for (const Choice<E>& choice : choiceTable(E{}))
        if (choice.name == name) return choice.value;
    return std::nullopt;
}
// Every config name of the choice, in table order (the order the key reference lists them in).
template <NamedChoice E>
std::vector<std::string> choiceNames() {
    std::vector<std::string> names;
    for (const Choice<E>& choice : choiceTable(E{})) names.emplace_back(choice.name);
    return names;
}

// mesh.elements: element kind of .geo meshing, as the .geo says, tetrahedra, or hexahedra.
enum class MeshElements { Auto, Tet, Hex };
constexpr std::array<Choice<MeshElements>, 3> choiceTable(MeshElements) {
    return {{{MeshElements::Auto, "auto"}, {MeshElements::Tet, "tet"}, {MeshElements::Hex, "hex"}}};
}

// boundary.<group>.type (engine/gas/GasBoundary.hpp: gas::BoundaryKind).
enum class BoundaryType { VelocityInlet, MassFlowInlet, PressureOutlet, Wall, SlipWall };
constexpr std::array<Choice<BoundaryType>, 5> choiceTable(BoundaryType) {
    return {{{BoundaryType::VelocityInlet, "velocity_inlet"},
             {BoundaryType::MassFlowInlet, "mass_flow_inlet"},
             {BoundaryType::PressureOutlet, "pressure_outlet"},
             {BoundaryType::Wall, "wall"},
             {BoundaryType::SlipWall, "slip_wall"}}};
}

// [gas] choices; engine/gas/GasSettings.hpp uses these enums under its own names and says what they mean.
enum class TurbulenceModel { Laminar, RealizableKEpsilon };
constexpr std::array<Choice<TurbulenceModel>, 2> choiceTable(TurbulenceModel) {
    return {{{TurbulenceModel::Laminar, "laminar"}, {TurbulenceModel::RealizableKEpsilon, "realizable_k_epsilon"}}};
}
enum class MomentumModel { A, B };
constexpr std::array<Choice<MomentumModel>, 2> choiceTable(MomentumModel) {
    return {{{MomentumModel::A, "A"}, {MomentumModel::B, "B"}}};
}
enum class ConvectionScheme { Upwind, VanLeer };
constexpr std::array<Choice<ConvectionScheme>, 2> choiceTable(ConvectionScheme) {
    return {{{ConvectionScheme::Upwind, "upwind"}, {ConvectionScheme::VanLeer, "van_leer"}}};
}
enum class GradientChoice { Auto, Linear, Quadratic };
constexpr std::array<Choice<GradientChoice>, 3> choiceTable(GradientChoice) {
    return {{{GradientChoice::Auto, "auto"}, {GradientChoice::Linear, "linear"}, {GradientChoice::Quadratic, "quadratic"}}};
}
// Auto: FaceFlux with [particles], CellGradient without (resolved by gas::GasSettings::fromParams).
enum class VelocityUpdate { Auto, CellGradient, FaceFlux };
constexpr std::array<Choice<VelocityUpdate>, 3> choiceTable(VelocityUpdate) {
    return {{{VelocityUpdate::Auto, "auto"}, {VelocityUpdate::CellGradient, "cell_gradient"},
             {VelocityUpdate::FaceFlux, "face_flux"}}};
}
enum class TimeScheme { Euler, Bdf2 };
constexpr std::array<Choice<TimeScheme>, 2> choiceTable(TimeScheme) {
    return {{{TimeScheme::Euler, "euler"}, {TimeScheme::Bdf2, "bdf2"}}};
}
enum class MomentumPredictor { On, Off };
constexpr std::array<Choice<MomentumPredictor>, 2> choiceTable(MomentumPredictor) {
    return {{{MomentumPredictor::On, "on"}, {MomentumPredictor::Off, "off"}}};
}
enum class PressurePreconditioner { Auto, Jacobi, BlockIncompleteCholesky, TwoLevelAggregation };
constexpr std::array<Choice<PressurePreconditioner>, 4> choiceTable(PressurePreconditioner) {
    return {{{PressurePreconditioner::Auto, "auto"},
             {PressurePreconditioner::Jacobi, "jacobi"},
             {PressurePreconditioner::BlockIncompleteCholesky, "incomplete_cholesky"},
             {PressurePreconditioner::TwoLevelAggregation, "two_level"}}};
}

// [particles] choices (engine/dem/SizeDistribution.hpp, DemSetup.cpp).
enum class SizeDistributionKind { Monodisperse, LogNormal, Classes };
constexpr std::array<Choice<SizeDistributionKind>, 3> choiceTable(SizeDistributionKind) {
    return {{{SizeDistributionKind::Monodisperse, "monodisperse"}, {SizeDistributionKind::LogNormal, "log_normal"},
             {SizeDistributionKind::Classes, "classes"}}};
}
// The characteristic diameter a log-normal is given by: the Sauter mean d32 or the median d50 of its basis.
enum class CharacteristicDiameter { D32, D50 };
constexpr std::array<Choice<CharacteristicDiameter>, 2> choiceTable(CharacteristicDiameter) {
    return {{{CharacteristicDiameter::D32, "d32"}, {CharacteristicDiameter::D50, "d50"}}};
}
enum class DistributionBasis { Number, Volume };
constexpr std::array<Choice<DistributionBasis>, 2> choiceTable(DistributionBasis) {
    return {{{DistributionBasis::Number, "number"}, {DistributionBasis::Volume, "volume"}}};
}
enum class CountOf { Particles, Parcels };
constexpr std::array<Choice<CountOf>, 2> choiceTable(CountOf) {
    return {{{CountOf::Particles, "particles"}, {CountOf::Parcels, "parcels"}}};
}
enum class FillPattern { Random, Lattice };
constexpr std::array<Choice<FillPattern>, 2> choiceTable(FillPattern) {
    return {{{FillPattern::Random, "random"}, {FillPattern::Lattice, "lattice"}}};
}

// [coarse_graining] choices (engine/dem/CoarseGraining.hpp says what they mean).
enum class ContactScaling { L3, L2, Restitution, RestitutionL3 };
constexpr std::array<Choice<ContactScaling>, 4> choiceTable(ContactScaling) {
    return {{{ContactScaling::L3, "l3"}, {ContactScaling::L2, "l2"}, {ContactScaling::Restitution, "restitution"},
             {ContactScaling::RestitutionL3, "restitution_l3"}}};
}
enum class PropertyScaling { None, Pi };
constexpr std::array<Choice<PropertyScaling>, 2> choiceTable(PropertyScaling) {
    return {{{PropertyScaling::None, "none"}, {PropertyScaling::Pi, "pi"}}};
}
enum class TimeStepBasis { Parcel, Particle };
constexpr std::array<Choice<TimeStepBasis>, 2> choiceTable(TimeStepBasis) {
    return {{{TimeStepBasis::Parcel, "parcel"}, {TimeStepBasis::Particle, "particle"}}};
}

// [coupling] choices (engine/coupling/CouplingSystem.hpp, VoidageMapping.hpp).
enum class VoidageModel { Centroid, Divided };
constexpr std::array<Choice<VoidageModel>, 2> choiceTable(VoidageModel) {
    return {{{VoidageModel::Centroid, "centroid"}, {VoidageModel::Divided, "divided"}}};
}
enum class VoidageSmoothing { None, CellClusters, Diffusion };
constexpr std::array<Choice<VoidageSmoothing>, 3> choiceTable(VoidageSmoothing) {
    return {{{VoidageSmoothing::None, "none"}, {VoidageSmoothing::CellClusters, "cell_clusters"},
             {VoidageSmoothing::Diffusion, "diffusion"}}};
}
enum class GasVelocityAtParcel { Cell, Gradient };
constexpr std::array<Choice<GasVelocityAtParcel>, 2> choiceTable(GasVelocityAtParcel) {
    return {{{GasVelocityAtParcel::Cell, "cell"}, {GasVelocityAtParcel::Gradient, "gradient"}}};
}
enum class CouplingScheme { Concurrent, Sequential };
constexpr std::array<Choice<CouplingScheme>, 2> choiceTable(CouplingScheme) {
    return {{{CouplingScheme::Concurrent, "concurrent"}, {CouplingScheme::Sequential, "sequential"}}};
}
enum class VoidageRate { Positions, SolidsFlux };
constexpr std::array<Choice<VoidageRate>, 2> choiceTable(VoidageRate) {
    return {{{VoidageRate::Positions, "positions"}, {VoidageRate::SolidsFlux, "solids_flux"}}};
}

struct MeshParams {
    std::filesystem::path file;     // .geo (meshed at start-up) or .msh, relative to the case folder
    double size = 0.0;              // target cell size for .geo meshing [m]; 0 = the .geo's own sizes
    MeshElements elements = MeshElements::Auto;  // .geo meshing: as the .geo says, tetrahedra or hexahedra
    bool renumber = false;          // reorder cells for memory locality (RCM on the cell graph)

    friend bool operator==(const MeshParams&, const MeshParams&) = default;
};

struct BoundaryParams {
    std::string name;               // physical surface group name in the mesh
    BoundaryType type = BoundaryType::Wall;
    std::optional<Vector3> velocity;       // velocity_inlet: superficial velocity vector [m/s]
    std::optional<double> normalVelocity;  // velocity_inlet: superficial velocity into the domain [m/s]
    std::optional<double> massFlow;        // mass_flow_inlet [kg/s]
    double pressure = 0.0;                 // pressure_outlet: gauge pressure [Pa]
    // Parcel–wall contact with this patch (solid for parcels: every type but pressure_outlet); an empty
    // value takes the particle material's ([particles]).
    std::optional<double> wallYoungsModulus;     // [Pa]
    std::optional<double> wallPoissonRatio;
    std::optional<double> wallRestitution;
    std::optional<double> wallFriction;          // sliding friction parcel–wall
    std::optional<double> wallRollingFriction;   // rolling friction parcel–wall
    int line = 0;                          // config line of the [boundary.<name>] table, for messages

    friend bool operator==(const BoundaryParams&, const BoundaryParams&) = default;
};

struct GasParams {
    double density = 1.184;         // [kg/m3]
    double viscosity = 1.855e-5;    // dynamic [Pa s]
    double dt = 5e-5;               // gas time step [s]
    TurbulenceModel turbulence = TurbulenceModel::Laminar;
    double turbulenceIntensity = 0.05;   // inlet u' / |u| of the k–epsilon model
    double turbulenceLengthScale = 0.01; // inlet turbulence length scale l [m]
    MomentumModel momentumModel = MomentumModel::A;  // volume-averaging form (A: Zhou et al. 2010, set II)
    double voidage = 1.0;              // prescribed voidage of a pure-CFD run (porous zone, verification)
    ConvectionScheme convection = ConvectionScheme::VanLeer;
    GradientChoice gradient = GradientChoice::Auto;
    VelocityUpdate velocityUpdate = VelocityUpdate::Auto;
    TimeScheme timeScheme = TimeScheme::Euler;
    MomentumPredictor momentumPredictor = MomentumPredictor::On;
    int correctors = 2;                // PISO pressure correctors
    int outerCorrectors = 1;           // > 1 (with relaxation < 1): SIMPLE/PIMPLE outer iterations
    int nonOrthogonalCorrectors = 1;
    double velocityRelaxation = 1.0;
    double pressureRelaxation = 1.0;
    double pressureTolerance = 1e-10;  // relative residual of the pressure solve
    double pressureReduction = 0.005;  // residual reduction of the solves before the step's last
    PressurePreconditioner pressurePreconditioner = PressurePreconditioner::Auto;
    bool forceDt = false;              // accept a dt whose inlet Courant number refuses it (GasEffects)

    friend bool operator==(const GasParams&, const GasParams&) = default;
};

// One row of a tabulated size distribution ([[particles.size_class]]).
struct SizeClassParams {
    double diameter = 0.0;   // primary diameter of the class [m]
    double fraction = 0.0;   // its share by number or by volume (particles.distribution_basis)
    std::optional<double> scaleFactor;   // its own coarse-graining l (default coarse_graining.scale_factor)

    friend bool operator==(const SizeClassParams&, const SizeClassParams&) = default;
};

struct ParticleParams {
    double density = 2500.0;        // primary particle density [kg/m3]
    double diameter = 0.0;          // primary diameter d0 [m], the log-normal's d32 / d50 (diameterIs), or
                                    // with size classes their Sauter mean (derived by the reader)
    SizeDistributionKind sizeDistribution = SizeDistributionKind::Monodisperse;  // engine/dem/SizeDistribution.hpp
    CharacteristicDiameter diameterIs = CharacteristicDiameter::D32;             // log_normal: d32 or d50 of the basis
    DistributionBasis distributionBasis = DistributionBasis::Volume;             // log_normal, classes
    std::vector<SizeClassParams> sizeClasses;      // classes: the table
    double geometricStd = 0.0;                     // log_normal: σ_g > 1
    double sizeCutoff = 3.0;                       // log_normal: truncation at σ_g^(±cutoff) around the median
    long long count = 0;            // number of primary particles represented (or parcels, see countOf)
    CountOf countOf = CountOf::Particles;  // primary particles (divided by l^3) or parcels
    std::string fill;               // e.g. "box [x0,y0,z0] [x1,y1,z1]" or "below 0.15"
    std::string fillWhere;          // "file:line:column" of the fill key, for messages
    FillPattern fillPattern = FillPattern::Random;  // random sequential addition, or fcc lattice from the bottom up
    double fillSolidsFraction = 0.5;    // lattice: solids volume fraction of the packing
    std::string contact = "hertz_mindlin";   // a dem::ContactModelRegistry name
    double youngsModulus = 1e7;     // [Pa]
    double poissonRatio = 0.3;
    double restitution = 0.9;
    double friction = 0.3;          // sliding friction coefficient C_fs
    double rollingFriction = 0.0;   // C_fr; 0 = no rolling-resistance node
    std::string rollingModel = "cdt";        // a dem::RollingModelRegistry name
    double rollingDamping = 0.3;    // EPSD viscous damping ratio η_r
    bool rotation = true;
    double characteristicVelocity = 0.0; // linear_spring_dashpot: V_c for k_n (LIGGGHTS hooke) [m/s]
    unsigned seed = 1;
    double neighbourSkin = 0.25;    // Verlet skin as a fraction of the parcel diameter

    friend bool operator==(const ParticleParams&, const ParticleParams&) = default;
};

struct CoarseGrainingParams {
    double scaleFactor = 1.0;               // l = d_parcel / d0
    ContactScaling contactScaling = ContactScaling::L3;
    TimeStepBasis timeStepBasis = TimeStepBasis::Parcel;   // parcel (PBCG) or primary particle (CG)
    double parcelVoidage = 0.0;             // restitution scalings: voidage inside a parcel eps_C (Lu & Benyahia)
    PropertyScaling propertyScaling = PropertyScaling::None;  // pi: Π scaling of density and gas viscosity (Link et al. 2009)

    friend bool operator==(const CoarseGrainingParams&, const CoarseGrainingParams&) = default;
};

// One voidage band of an EMMS correlation H_d = A (Re + B)^C / s (Zhang et al. 2010); A, B, C are cubic
// polynomials in the voidage, coefficients listed from the constant term up.
struct EmmsBandParams {
    double voidageMin = 0.0;
    double voidageMax = 0.0;
    std::array<double, 4> a{}, b{}, c{};

    friend bool operator==(const EmmsBandParams&, const EmmsBandParams&) = default;
};

// coupling.drag_correction's name for no correction (not a registered model).
inline constexpr const char* kNoDragCorrection = "none";

struct CouplingParams {
    std::string drag = "gidaspow";               // a coupling::DragLawRegistry name
    std::optional<std::string> dragCorrection;   // a coupling::EmmsRegistry name; none = "none" (no correction)
    VoidageModel voidage = VoidageModel::Centroid;
    VoidageSmoothing smoothing = VoidageSmoothing::None;
    GasVelocityAtParcel gasVelocityAtParcel = GasVelocityAtParcel::Cell;   // cell value, or reconstructed at the parcel
    CouplingScheme scheme = CouplingScheme::Concurrent;   // CouplingSequentialEffect.cpp
    VoidageRate voidageRate = VoidageRate::Positions;     // engine/coupling/SolidsFluxRate.hpp
    double clusterSize = 0.0;       // cell_clusters: cluster edge length [m] (0 = use clusterCells)
    int clusterCells = 8;           // cell_clusters: cells per cluster when clusterSize = 0
    double minVoidage = 0.35;       // clamp floor for the voidage
    double bandwidth = 0.0;         // diffusion smoothing: Gaussian bandwidth b = sqrt(4 D T) [m]
    double emmsScale = 1.0;         // drag_correction "table": the scale s of H_d = A (Re + B)^C / s
    std::vector<EmmsBandParams> emmsBands;  // drag_correction "table": power-law bands ...
    std::filesystem::path emmsFile;         // ... or a CSV table H_d(eps[, Re]), case-relative

    friend bool operator==(const CouplingParams&, const CouplingParams&) = default;
};

struct TimeParams {
    double end = 1.0;               // simulated end time [s]
    std::optional<double> demDt;    // explicit DEM step [s]; empty = "auto"
    bool forceDt = false;

    friend bool operator==(const TimeParams&, const TimeParams&) = default;
};

struct ProbeParams {
    std::string name;
    Vector3 point{};

    friend bool operator==(const ProbeParams&, const ProbeParams&) = default;
};

struct PressureDropParams {
    std::string name, from, to;

    friend bool operator==(const PressureDropParams&, const PressureDropParams&) = default;
};

// Where a file keeps its array bytes (VTK file formats, "XML File Formats": format="binary" or "appended").
// Inline: each DataArray holds its zlib blocks as base64 text, so the whole file is well-formed XML; every
// reader opens it. Appended: the raw blocks follow the XML in one <AppendedData> section, a quarter smaller
// and up to a seventh faster to write (README, Output), but readers whose expat defers reparsing of large
// tokens (expat 2.6, and Debian 12's expat 2.5.0-1+deb12u2 and later with the backported fix) parse into
// the raw bytes and refuse the file unless their VTK turns the deferral off: ParaView 5.11 on a current
// Debian 12 opens none of them.
enum class VtkEncoding { Inline, Appended };
constexpr std::array<Choice<VtkEncoding>, 2> choiceTable(VtkEncoding) {
    return {{{VtkEncoding::Inline, "inline"}, {VtkEncoding::Appended, "appended"}}};
}

struct OutputParams {
    double vtkInterval = 0.05;      // [s]; 0 = only the final state
    double statisticsFrom = 0.0;    // start of the statistics window [s]
    double probeInterval = 0.0;     // probes.csv row interval [s]; 0 = every coupling step
    double checkpointInterval = 0.0; // periodic checkpoint interval [s]; 0 = only on SIGINT/SIGTERM
    int profileBins = 0;            // axial voidage profile bins; 0 = the mesh's own z resolution
    VtkEncoding vtkEncoding = VtkEncoding::Inline;
    std::vector<ProbeParams> probes;
    std::vector<PressureDropParams> pressureDrops;

    friend bool operator==(const OutputParams&, const OutputParams&) = default;
};

struct CaseParams {
    std::string name;                       // case name (folder name unless [case] name is given)
    std::filesystem::path caseDir;          // folder of case.toml; relative paths resolve against it
    std::filesystem::path configFile;
    MeshParams mesh;
    std::vector<BoundaryParams> boundaries;
    std::optional<GasParams> gas;
    std::optional<ParticleParams> particles;
    CoarseGrainingParams coarseGraining;
    CouplingParams coupling;
    TimeParams time;
    OutputParams output;
    Vector3 gravity{0.0, 0.0, -9.81};       // [m/s2]
    // The sections effects declare for their own keys (CGDEM_REGISTER_CONFIG_SECTION) that the case gives,
    // by path, with every key's validated value (defaults filled in). Absent section: not in the map.
    std::map<std::string, std::map<std::string, config::ConfigValue>> effectSections;

    friend bool operator==(const CaseParams&, const CaseParams&) = default;
};

} // namespace cgdem
