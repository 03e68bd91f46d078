#pragma once
// Typed parameters of a case, one struct per config section (Lethe-style). io/Config fills them from
// case.toml through the schema in io/ConfigSchema.cpp, which holds every key's default, validator and
// help text; the engine only ever sees these structs. Optional sections are std::optional: an absent
// section means the effect is off and its graph nodes and arrays do not exist.
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/graph/ConfigKeys.hpp"

namespace cgdem {

using Vector3 = std::array<double, 3>;

struct MeshParams {
    std::filesystem::path file;     // .geo (meshed at start-up) or .msh, relative to the case folder
    double size = 0.0;              // target cell size for .geo meshing [m]; 0 = the .geo's own sizes
    std::string elements = "auto";  // .geo meshing: "auto" (as the .geo says), "tet", "hex"
    bool renumber = false;          // reorder cells for memory locality (RCM on the cell graph)

    friend bool operator==(const MeshParams&, const MeshParams&) = default;
};

struct BoundaryParams {
    std::string name;               // physical surface group name in the mesh
    std::string type;               // velocity_inlet | mass_flow_inlet | pressure_outlet | wall | slip_wall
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
    std::string turbulence = "laminar";  // laminar | realizable_k_epsilon
    double turbulenceIntensity = 0.05;   // inlet u' / |u| of the k–epsilon model
    double turbulenceLengthScale = 0.01; // inlet turbulence length scale l [m]
    std::string momentumModel = "A";  // volume-averaging form (A | B; A: Zhou et al. 2010, set II)
    double voidage = 1.0;              // prescribed voidage of a pure-CFD run (porous zone, verification)
    std::string convection = "van_leer";  // upwind | van_leer
    std::string gradient = "auto";        // auto | linear | quadratic
    std::string velocityUpdate = "auto";  // auto | cell_gradient | face_flux
    std::string timeScheme = "euler";     // euler | bdf2
    std::string momentumPredictor = "on";  // on | off
    int correctors = 2;                // PISO pressure correctors
    int outerCorrectors = 1;           // > 1 (with relaxation < 1): SIMPLE/PIMPLE outer iterations
    int nonOrthogonalCorrectors = 1;
    double velocityRelaxation = 1.0;
    double pressureRelaxation = 1.0;
    double pressureTolerance = 1e-10;  // relative residual of the pressure solve
    double pressureReduction = 0.005;  // residual reduction of the solves before the step's last
    std::string pressurePreconditioner = "auto";  // auto | jacobi | incomplete_cholesky | two_level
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
    std::string sizeDistribution = "monodisperse"; // "log_normal" | "classes" (engine/dem/SizeDistribution.hpp)
    std::string diameterIs = "d32";                // log_normal: "d32" or "d50" of the basis
    std::string distributionBasis = "volume";      // log_normal, classes: "number" or "volume"
    std::vector<SizeClassParams> sizeClasses;      // classes: the table
    double geometricStd = 0.0;                     // log_normal: σ_g > 1
    double sizeCutoff = 3.0;                       // log_normal: truncation at σ_g^(±cutoff) around the median
    long long count = 0;            // number of primary particles represented (or parcels, see countOf)
    std::string countOf = "particles"; // "particles" (divided by l^3) or "parcels"
    std::string fill;               // e.g. "box [x0,y0,z0] [x1,y1,z1]" or "below 0.15"
    std::string fillWhere;          // "file:line:column" of the fill key, for messages
    std::string fillPattern = "random"; // "random" (sequential addition) or "lattice" (fcc, from the bottom up)
    double fillSolidsFraction = 0.5;    // lattice: solids volume fraction of the packing
    std::string contact = "hertz_mindlin";
    double youngsModulus = 1e7;     // [Pa]
    double poissonRatio = 0.3;
    double restitution = 0.9;
    double friction = 0.3;          // sliding friction coefficient C_fs
    double rollingFriction = 0.0;   // C_fr; 0 = no rolling-resistance node
    std::string rollingModel = "cdt";
    double rollingDamping = 0.3;    // EPSD viscous damping ratio η_r
    bool rotation = true;
    double characteristicVelocity = 0.0; // linear_spring_dashpot: V_c for k_n (LIGGGHTS hooke) [m/s]
    unsigned seed = 1;
    double neighbourSkin = 0.25;    // Verlet skin as a fraction of the parcel diameter

    friend bool operator==(const ParticleParams&, const ParticleParams&) = default;
};

struct CoarseGrainingParams {
    double scaleFactor = 1.0;               // l = d_parcel / d0
    std::string contactScaling = "l3";      // l3 | l2 | restitution | restitution_l3
    std::string timeStepBasis = "parcel";   // parcel (PBCG) | particle (CG)
    double parcelVoidage = 0.0;             // restitution scalings: voidage inside a parcel eps_C (Lu & Benyahia)
    std::string propertyScaling = "none";   // none | pi (Π scaling of density and gas viscosity, Link et al. 2009)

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

struct CouplingParams {
    std::string drag = "gidaspow";
    std::string dragCorrection = "none";
    std::string voidage = "centroid";
    std::string smoothing = "none";
    std::string gasVelocityAtParcel = "cell";   // "cell" or "gradient" (reconstructed at the parcel)
    std::string scheme = "concurrent";          // "concurrent" or "sequential" (CouplingSequentialEffect.cpp)
    std::string voidageRate = "positions";      // "positions" or "solids_flux" (engine/coupling/SolidsFluxRate.hpp)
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
