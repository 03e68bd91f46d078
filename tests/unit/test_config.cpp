// Case config reader: good configs load and round-trip through resolvedToml, defaults fill in from the
// schema, overrides are validated like the file, and each kind of bad input throws an InputError whose
// message starts with "file:line:" of the offending node and names the key.
#include "TestFolder.hpp"
#include "engine/coupling/DragLaw.hpp"
#include "engine/coupling/EmmsCorrection.hpp"
#include "engine/dem/ContactModel.hpp"
#include "engine/dem/RollingModel.hpp"
#include "engine/gas/GasSettings.hpp"
#include "io/Config.hpp"
#include "io/ConfigSchema.hpp"
#include "io/NearestName.hpp"
#include "mesh/InputError.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace cgdem;
using namespace cgdem::io;

namespace {

using cgdem::test::testFolder;

fs::path writeFile(const fs::path& dir, const std::string& name, const std::string& content) {
    fs::path file = dir / name;
    std::ofstream out(file, std::ios::binary);
    out << content;
    return file;
}

// 1-based line of the first line containing `needle`; the expected line comes from the input text.
int lineOf(const std::string& content, const std::string& needle) {
    const auto at = content.find(needle);
    EXPECT_NE(at, std::string::npos) << needle;
    return 1 + static_cast<int>(std::count(content.begin(), content.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

std::string errorOf(const fs::path& path, const std::vector<std::string>& overrides = {}) {
    try {
        loadConfig(path, overrides);
    } catch (const InputError& error) {
        return error.what();
    }
    ADD_FAILURE() << "no InputError for " << path;
    return "";
}

// The message must start with "<path>:<line>:" (line 0 = no line) and contain every fragment.
void expectError(const fs::path& path, int line, const std::vector<std::string>& fragments,
                 const std::vector<std::string>& overrides = {}) {
    const std::string message = errorOf(path, overrides);
    const std::string prefix = path.string() + (line > 0 ? ":" + std::to_string(line) + ":" : ":");
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << "expected prefix '" << prefix << "' in: " << message;
    EXPECT_NE(message.find(path.filename().string() + (line > 0 ? ":" + std::to_string(line) : "")), std::string::npos);
    for (const auto& fragment : fragments) EXPECT_NE(message.find(fragment), std::string::npos) << fragment << " in: " << message;
}

const std::string minimal = "[mesh]\nfile = \"bed.geo\"\n";
const std::string particlesBlock =
    "[particles]\ndiameter = 1.52e-3\ncount = 1000\nfill = \"below 0.15\"\n";

// A bad config: `content`, whose offending line contains `needle`, must fail there naming the key.
void expectBadLine(const std::string& name, const std::string& content, const std::string& needle,
                   const std::vector<std::string>& fragments) {
    const fs::path file = writeFile(testFolder(), name, content);
    expectError(file, lineOf(content, needle), fragments);
}

const std::string fullConfig = R"([case]
name = "rect_bed"
gravity = [0.0, -9.81, 0.0]

[mesh]
file = "bed.geo"
size = 0.003
elements = "hex"
renumber = true

[boundary.inlet]
type = "velocity_inlet"
velocity = [0, 0, 1.2]

[boundary.outlet]
type = "pressure_outlet"
pressure = 101.5

[boundary.walls]
type = "wall"

[boundary.distributor]
type = "mass_flow_inlet"
mass_flow = 0.0315

[boundary.top]
type = "velocity_inlet"
normal_velocity = 0.5

[gas]
density = 1.184
viscosity = 1.855e-5
dt = 5e-5
turbulence = "laminar"
momentum_model = "B"
voidage = 0.9
convection = "upwind"
time_scheme = "bdf2"
correctors = 3
outer_correctors = 2
non_orthogonal_correctors = 0
velocity_relaxation = 0.7
pressure_relaxation = 0.3
pressure_tolerance = 1e-8
pressure_preconditioner = "two_level"

[particles]
density = 2523
diameter = 1.52e-3
count = 1108700
count_of = "particles"
fill = "box [0, 0, 0] [0.15, 0.15, 0.15]"
contact = "hertz_mindlin"
youngs_modulus = 1e7
poisson_ratio = 0.3
restitution = 0.97
friction = 0.15
rolling_friction = 0.001
rolling_model = "epsd"
rotation = true
seed = 42

[coarse_graining]
scale_factor = 3
contact_scaling = "restitution_l3"
parcel_voidage = 0.4
time_step_basis = "particle"

[coupling]
drag = "gidaspow_blend"
drag_correction = "table"
emms_scale = 1.376
voidage = "divided"
smoothing = "cell_clusters"
cluster_size = 0.012
min_voidage = 0.3

[[coupling.emms_band]]
voidage_min = 0.65
voidage_max = 0.712
a = [-0.70, 3.35, -5.36, 2.93]
b = [107.42, -509.47, 799.18, -414.05]
c = [3.87, -16.80, 29.54, -17.62]

[[coupling.emms_band]]
voidage_min = 0.712
voidage_max = 0.976
a = [0.99, -2.09, 0.08, 1.33]
b = [25.28, -79.46, 83.31, -29.12]
c = [0.91, 4.52, -11.89, 6.76]

[residence_time]
region = "box [0, 0, 0] [0.1, 0.1, 0.05]"

[time]
end = 20.0
dem_dt = 1e-5
force_dt = true

[output]
vtk_interval = 0.05
statistics_from = 5.0

[[output.probe]]
name = "p0"
point = [0.075, 0.075, 0.0]

[[output.probe]]
name = "p36"
point = [0.075, 0.075, 0.36]

[[output.pressure_drop]]
name = "bed"
from = "p0"
to = "p36"
)";

// Round trips change only where the config came from, not what it says.
CaseParams comparable(CaseParams params) {
    params.configFile.clear();
    for (auto& boundary : params.boundaries) boundary.line = 0;
    if (params.particles) params.particles->fillWhere.clear();
    return params;
}

double schemaDefault(const std::string& section, const std::string& key) {
    return std::get<double>(*findKey(*findSection(section), key)->defaultValue);
}

} // namespace

// --- good configs --------------------------------------------------------------------------------------

TEST(Config, FullConfigReadsEveryValue) {
    const fs::path file = writeFile(testFolder(), "case.toml", fullConfig);
    const CaseParams params = loadConfig(file.parent_path());
    EXPECT_EQ(params.name, "rect_bed");
    EXPECT_EQ(params.configFile, file);
    EXPECT_EQ(params.caseDir, file.parent_path());
    EXPECT_EQ(params.mesh.file, fs::path("bed.geo"));
    EXPECT_DOUBLE_EQ(params.mesh.size, 0.003);
    EXPECT_EQ(params.mesh.elements, MeshElements::Hex);
    EXPECT_TRUE(params.mesh.renumber);

    ASSERT_EQ(params.boundaries.size(), 5u);
    std::vector<std::string> names;
    for (const auto& boundary : params.boundaries) names.push_back(boundary.name);
    EXPECT_EQ(names, (std::vector<std::string>{"distributor", "inlet", "outlet", "top", "walls"}));
    const auto& inlet = params.boundaries[1];
    EXPECT_EQ(inlet.type, BoundaryType::VelocityInlet);
    ASSERT_TRUE(inlet.velocity);
    EXPECT_EQ(*inlet.velocity, (Vector3{0.0, 0.0, 1.2}));
    EXPECT_FALSE(inlet.normalVelocity);
    EXPECT_EQ(inlet.line, lineOf(fullConfig, "[boundary.inlet]"));
    EXPECT_DOUBLE_EQ(*params.boundaries[0].massFlow, 0.0315);
    EXPECT_DOUBLE_EQ(params.boundaries[2].pressure, 101.5);
    EXPECT_DOUBLE_EQ(*params.boundaries[3].normalVelocity, 0.5);

    ASSERT_TRUE(params.gas && params.particles);
    EXPECT_DOUBLE_EQ(params.gas->viscosity, 1.855e-5);
    EXPECT_EQ(params.gas->momentumModel, MomentumModel::B);
    EXPECT_EQ(params.gravity, (Vector3{0.0, -9.81, 0.0}));
    EXPECT_DOUBLE_EQ(params.gas->voidage, 0.9);
    EXPECT_EQ(params.gas->convection, ConvectionScheme::Upwind);
    EXPECT_EQ(params.gas->timeScheme, TimeScheme::Bdf2);
    EXPECT_EQ(params.gas->correctors, 3);
    EXPECT_EQ(params.gas->outerCorrectors, 2);
    EXPECT_EQ(params.gas->nonOrthogonalCorrectors, 0);
    EXPECT_DOUBLE_EQ(params.gas->velocityRelaxation, 0.7);
    EXPECT_DOUBLE_EQ(params.gas->pressureRelaxation, 0.3);
    EXPECT_DOUBLE_EQ(params.gas->pressureTolerance, 1e-8);
    EXPECT_EQ(params.gas->pressurePreconditioner, PressurePreconditioner::TwoLevelAggregation);
    EXPECT_EQ(gas::GasSettings::fromParams(*params.gas, params.gravity, "case.toml").pressurePreconditioner,
              gas::PressurePreconditioner::TwoLevelAggregation);
    EXPECT_DOUBLE_EQ(params.particles->density, 2523.0);
    EXPECT_EQ(params.particles->count, 1108700);
    EXPECT_DOUBLE_EQ(params.particles->restitution, 0.97);
    EXPECT_DOUBLE_EQ(params.particles->rollingFriction, 0.001);
    EXPECT_EQ(params.particles->rollingModel, "epsd");
    EXPECT_EQ(params.particles->seed, 42u);
    EXPECT_DOUBLE_EQ(params.coarseGraining.scaleFactor, 3.0);
    EXPECT_EQ(params.coarseGraining.contactScaling, ContactScaling::RestitutionL3);
    EXPECT_DOUBLE_EQ(params.coarseGraining.parcelVoidage, 0.4);
    EXPECT_EQ(params.coarseGraining.timeStepBasis, TimeStepBasis::Particle);
    EXPECT_EQ(params.coupling.drag, "gidaspow_blend");
    EXPECT_DOUBLE_EQ(params.coupling.clusterSize, 0.012);
    EXPECT_DOUBLE_EQ(params.coupling.minVoidage, 0.3);
    EXPECT_DOUBLE_EQ(params.coupling.emmsScale, 1.376);
    ASSERT_EQ(params.coupling.emmsBands.size(), 2u);
    EXPECT_DOUBLE_EQ(params.coupling.emmsBands[1].voidageMax, 0.976);
    EXPECT_EQ(params.coupling.emmsBands[0].b, (std::array<double, 4>{107.42, -509.47, 799.18, -414.05}));
    EXPECT_DOUBLE_EQ(params.time.end, 20.0);
    ASSERT_TRUE(params.time.demDt);
    EXPECT_DOUBLE_EQ(*params.time.demDt, 1e-5);
    EXPECT_TRUE(params.time.forceDt);
    ASSERT_EQ(params.output.probes.size(), 2u);
    EXPECT_EQ(params.output.probes[1].name, "p36");
    EXPECT_DOUBLE_EQ(params.output.probes[1].point[2], 0.36);
    ASSERT_EQ(params.output.pressureDrops.size(), 1u);
    EXPECT_EQ(params.output.pressureDrops[0].from, "p0");
    EXPECT_EQ(params.output.pressureDrops[0].to, "p36");
}

TEST(Config, ResolvedTomlRoundTripsExactly) {
    const fs::path dir = testFolder();
    const CaseParams original = loadConfig(writeFile(dir, "case.toml", fullConfig));
    const std::string resolved = resolvedToml(original);
    const CaseParams reloaded = loadConfig(writeFile(dir, "resolved.toml", resolved));
    EXPECT_EQ(comparable(reloaded), comparable(original));
    EXPECT_EQ(resolvedToml(reloaded), resolved);

    // A config that leans on defaults round-trips too, and its resolved form spells the defaults out.
    // Mesh group names need not be bare TOML keys.
    const CaseParams sparse = loadConfig(
        writeFile(dir, "sparse.toml", minimal + "[boundary.\"side wall\"]\ntype = \"slip_wall\"\n[gas]\n" + particlesBlock));
    ASSERT_EQ(sparse.boundaries.size(), 1u);
    EXPECT_EQ(sparse.boundaries[0].name, "side wall");
    const std::string sparseResolved = resolvedToml(sparse);
    EXPECT_NE(sparseResolved.find("youngs_modulus"), std::string::npos);
    EXPECT_NE(sparseResolved.find("dem_dt = 'auto'"), std::string::npos) << sparseResolved;
    EXPECT_EQ(comparable(loadConfig(writeFile(dir, "sparse_resolved.toml", sparseResolved))), comparable(sparse));
}

// Found by fuzzing (tests/fuzz/fuzz_config): the resolved config of a .msh case wrote mesh.size and
// mesh.elements, which the reader refuses for a .msh, so case.resolved.toml of such a run did not load.
TEST(Config, ResolvedTomlOfAMshCaseLoads) {
    const fs::path dir = testFolder();
    const CaseParams original = loadConfig(writeFile(dir, "msh.toml", "[mesh]\nfile = \"bed.msh\"\nrenumber = true\n"));
    const std::string resolved = resolvedToml(original);
    EXPECT_EQ(resolved.find("size ="), std::string::npos) << resolved;
    const CaseParams reloaded = loadConfig(writeFile(dir, "msh_resolved.toml", resolved));
    EXPECT_EQ(resolvedToml(reloaded), resolved);
    EXPECT_TRUE(reloaded.mesh.renumber);
}

TEST(Config, ResolvedTomlWritesEveryApplicableKey) {
    const fs::path dir = testFolder();
    const auto resolved = toml::parse(resolvedToml(loadConfig(writeFile(dir, "case.toml", fullConfig))));
    for (const auto& section : configSchema()) {
        if (section.kind != SectionKind::Table) continue;
        const auto* table = resolved.at_path(section.path).as_table();
        ASSERT_NE(table, nullptr) << section.path;
        for (const auto& key : section.keys) {
            const bool conditional = key.appliesWhen.has_value();
            if (!conditional && (key.defaultValue || key.required)) {
                EXPECT_TRUE(table->contains(key.name)) << section.path << "." << key.name;
            }
        }
    }
}

TEST(Config, DefaultsFillInFromTheSchema) {
    const fs::path dir = testFolder() / "my_case";
    fs::create_directories(dir);
    writeFile(dir, "case.toml", minimal + "[gas]\n" + particlesBlock);
    const CaseParams params = loadConfig(dir);
    EXPECT_EQ(params.name, "my_case");  // the folder name when [case] name is absent
    ASSERT_TRUE(params.gas);
    EXPECT_EQ(*params.gas, GasParams{});  // schema defaults agree with the struct's
    EXPECT_DOUBLE_EQ(params.gas->density, schemaDefault("gas", "density"));
    ParticleParams expected;
    expected.diameter = 1.52e-3;
    expected.count = 1000;
    expected.fill = "below 0.15";
    expected.fillWhere = params.particles->fillWhere;   // where the file gives it, for messages
    EXPECT_THAT(expected.fillWhere, ::testing::HasSubstr("case.toml:"));
    EXPECT_EQ(*params.particles, expected);
    EXPECT_EQ(params.coarseGraining, CoarseGrainingParams{});
    EXPECT_EQ(params.coupling, CouplingParams{});
    EXPECT_EQ(params.time, TimeParams{});
    EXPECT_FALSE(params.time.demDt);  // "auto"
    EXPECT_EQ(params.output, OutputParams{});
    EXPECT_DOUBLE_EQ(params.output.vtkInterval, schemaDefault("output", "vtk_interval"));
    EXPECT_EQ(params.mesh.elements, MeshElements::Auto);
    EXPECT_TRUE(params.boundaries.empty());

    // Absent [gas] / [particles] mean the effect is off.
    const CaseParams bare = loadConfig(writeFile(dir, "bare.toml", minimal));
    EXPECT_FALSE(bare.gas);
    EXPECT_FALSE(bare.particles);
}

TEST(Config, BoundsAreInclusiveOrExclusiveAsDeclared) {
    const fs::path dir = testFolder();
    const std::string edges = minimal + particlesBlock +
                              "restitution = 1.0\npoisson_ratio = -0.99\nfriction = 0\n[coarse_graining]\nscale_factor = 1\n";
    const CaseParams params = loadConfig(writeFile(dir, "edges.toml", edges));
    EXPECT_DOUBLE_EQ(params.particles->restitution, 1.0);
    EXPECT_DOUBLE_EQ(params.particles->poissonRatio, -0.99);
    EXPECT_DOUBLE_EQ(params.coarseGraining.scaleFactor, 1.0);

    const KeySchema& restitution = *findKey(*findSection("particles"), "restitution");
    EXPECT_FALSE(validationError(restitution, 1.0));
    EXPECT_TRUE(validationError(restitution, 1.0 + 1e-12));
    EXPECT_TRUE(validationError(restitution, 0.0));
    EXPECT_FALSE(validationError(restitution, 1e-12));
}

TEST(Config, OverridesApplyAndAreValidated) {
    const fs::path dir = testFolder();
    const fs::path file = writeFile(dir, "case.toml", fullConfig);
    const CaseParams params = loadConfig(file, {"coarse_graining.scale_factor=2", "boundary.inlet.velocity=[0,0,1.6]",
                                               "particles.rolling_model=cdt", "time.dem_dt=auto", "case.name=\"variant\""});
    EXPECT_DOUBLE_EQ(params.coarseGraining.scaleFactor, 2.0);
    EXPECT_EQ(*params.boundaries[1].velocity, (Vector3{0.0, 0.0, 1.6}));
    EXPECT_EQ(params.particles->rollingModel, "cdt");
    EXPECT_FALSE(params.time.demDt);
    EXPECT_EQ(params.name, "variant");

    // Quoted and bare strings are the same; a model switch brings its required keys with it.
    const std::string missing = errorOf(file, {"particles.contact=\"linear_spring_dashpot\""});
    EXPECT_EQ(missing.rfind("--set particles.contact=\"linear_spring_dashpot\":", 0), 0u) << missing;
    EXPECT_NE(missing.find("characteristic_velocity"), std::string::npos) << missing;
    const CaseParams spring = loadConfig(file, {"particles.contact=linear_spring_dashpot", "particles.characteristic_velocity=2"});
    EXPECT_EQ(spring.particles->contact, "linear_spring_dashpot");
    EXPECT_DOUBLE_EQ(spring.particles->characteristicVelocity, 2.0);

    // An override can switch a section on.
    const CaseParams gasOn = loadConfig(writeFile(dir, "minimal.toml", minimal), {"gas.density=1.2"});
    ASSERT_TRUE(gasOn.gas);
    EXPECT_DOUBLE_EQ(gasOn.gas->density, 1.2);
}

TEST(Config, BadOverridesNameTheOverride) {
    const fs::path file = writeFile(testFolder(), "case.toml", fullConfig);
    auto expectOverrideError = [&](const std::string& override, const std::vector<std::string>& fragments) {
        const std::string message = errorOf(file, {override});
        const std::string key = override.substr(0, override.find('='));
        EXPECT_EQ(message.rfind("--set " + key, 0), 0u) << message;
        for (const auto& fragment : fragments) EXPECT_NE(message.find(fragment), std::string::npos) << fragment << " in: " << message;
    };
    expectOverrideError("foo.bar=1", {"unknown key 'foo.bar'"});
    expectOverrideError("coarse_graining.scale_facter=3", {"unknown key", "did you mean 'scale_factor'?"});
    expectOverrideError("coarse_graining.scale=3", {"unknown key 'coarse_graining.scale'", "did you mean 'scale_factor'?"});
    expectOverrideError("coarse_graining.scale_factor=0.5", {"coarse_graining.scale_factor", "1 <= scale_factor"});
    expectOverrideError("gas.density=abc", {"gas.density", "expected a finite float", "\"abc\""});
    expectOverrideError("particles.contact=hertz", {"particles.contact", "hertz_mindlin", "linear_spring_dashpot"});
    expectOverrideError("output.probe.name=x", {"[[output.probe]]"});
    expectOverrideError("boundary.inlet=1", {"boundary.<name>.<key>"});
    expectOverrideError("nonsense", {"KEY=VALUE"});
    expectOverrideError("boundary.walls.velocity=[0,0,1]", {"boundary.walls.velocity", "velocity_inlet"});
}

TEST(Config, NearestNameFindsPlausibleTypos) {
    EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
    EXPECT_EQ(editDistance("resitution", "restitution"), 1u);
    EXPECT_EQ(editDistance("restiuttion", "restitution"), 1u);  // one transposition
    const std::vector<std::string> keys{"density", "restitution", "friction"};
    EXPECT_EQ(nearestName("restitiution", keys), "restitution");
    EXPECT_FALSE(nearestName("temperature", keys));
    // Shortened names: a prefix or a whole part, if only one candidate has it.
    const std::vector<std::string> scaling{"scale_factor", "contact_scaling", "property_scaling", "time_step_basis"};
    EXPECT_EQ(nearestName("scale", scaling), "scale_factor");
    EXPECT_EQ(nearestName("basis", scaling), "time_step_basis");
    EXPECT_FALSE(nearestName("scaling", scaling)) << "two candidates have it: no guess";
    EXPECT_FALSE(nearestName("ti", scaling)) << "too short to guess from";
}

TEST(Config, SchemaDescriptionListsEveryKey) {
    const std::string text = describeSchema();
    for (const auto& section : configSchema())
        for (const auto& key : section.keys) EXPECT_NE(text.find(key.name), std::string::npos) << key.name;
    EXPECT_NE(text.find("[[output.probe]]"), std::string::npos);
}

// --- model choices -------------------------------------------------------------------------------------

namespace {

const std::vector<std::string>& choicesOf(const std::string& section, const std::string& key) {
    const SectionSchema* schema = findSection(section);
    EXPECT_NE(schema, nullptr) << section;
    const KeySchema* found = schema ? findKey(*schema, key) : nullptr;
    EXPECT_NE(found, nullptr) << section << "." << key;
    static const std::vector<std::string> none;
    return found ? found->validator.choices : none;
}

// The enum's one name table (engine/graph/CaseParams.hpp) round-trips, and is what the schema offers for the
// key (and its default, if any, is one of its names).
template <class E>
void expectNameTableBacksKey(const std::string& section, const std::string& key, std::set<std::string>& covered) {
    const std::string dotted = section + "." + key;
    covered.insert(dotted);
    const std::vector<std::string> names = choiceNames<E>();
    ASSERT_FALSE(names.empty()) << dotted;
    EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size()) << dotted << ": a name twice";
    std::set<E> values;
    for (const Choice<E>& choice : choiceTable(E{})) values.insert(choice.value);
    EXPECT_EQ(values.size(), names.size()) << dotted << ": a value twice";
    for (const std::string& name : names) {
        const std::optional<E> value = choiceOf<E>(name);
        ASSERT_TRUE(value.has_value()) << dotted << " = " << name;
        EXPECT_EQ(nameOf(*value), name) << dotted;
    }
    EXPECT_FALSE(choiceOf<E>("no_such_name").has_value()) << dotted;
    EXPECT_EQ(choicesOf(section, key), names) << dotted << ": the schema's choices are not the name table's";
    const KeySchema* schema = findKey(*findSection(section), key);
    if (schema && schema->defaultValue) {
        EXPECT_TRUE(choiceOf<E>(std::get<std::string>(*schema->defaultValue)).has_value()) << dotted << ": default";
    }
}

} // namespace

TEST(ConfigChoices, EveryNameTableRoundTripsAndIsTheSchemasChoices) {
    std::set<std::string> covered;
    expectNameTableBacksKey<MeshElements>("mesh", "elements", covered);
    expectNameTableBacksKey<BoundaryType>("boundary", "type", covered);
    expectNameTableBacksKey<TurbulenceModel>("gas", "turbulence", covered);
    expectNameTableBacksKey<MomentumModel>("gas", "momentum_model", covered);
    expectNameTableBacksKey<ConvectionScheme>("gas", "convection", covered);
    expectNameTableBacksKey<GradientChoice>("gas", "gradient", covered);
    expectNameTableBacksKey<VelocityUpdate>("gas", "velocity_update", covered);
    expectNameTableBacksKey<TimeScheme>("gas", "time_scheme", covered);
    expectNameTableBacksKey<MomentumPredictor>("gas", "momentum_predictor", covered);
    expectNameTableBacksKey<PressurePreconditioner>("gas", "pressure_preconditioner", covered);
    expectNameTableBacksKey<SizeDistributionKind>("particles", "size_distribution", covered);
    expectNameTableBacksKey<CharacteristicDiameter>("particles", "diameter_is", covered);
    expectNameTableBacksKey<DistributionBasis>("particles", "distribution_basis", covered);
    expectNameTableBacksKey<CountOf>("particles", "count_of", covered);
    expectNameTableBacksKey<FillPattern>("particles", "fill_pattern", covered);
    expectNameTableBacksKey<ContactScaling>("coarse_graining", "contact_scaling", covered);
    expectNameTableBacksKey<PropertyScaling>("coarse_graining", "property_scaling", covered);
    expectNameTableBacksKey<TimeStepBasis>("coarse_graining", "time_step_basis", covered);
    expectNameTableBacksKey<VoidageModel>("coupling", "voidage", covered);
    expectNameTableBacksKey<VoidageSmoothing>("coupling", "smoothing", covered);
    expectNameTableBacksKey<GasVelocityAtParcel>("coupling", "gas_velocity_at_parcel", covered);
    expectNameTableBacksKey<CouplingScheme>("coupling", "scheme", covered);
    expectNameTableBacksKey<VoidageRate>("coupling", "voidage_rate", covered);
    expectNameTableBacksKey<VtkEncoding>("output", "vtk_encoding", covered);
    // Registry-backed keys (ConfigChoices.RegistryBackedKeysOfferExactlyTheRegistrysNames).
    for (const char* key : {"particles.contact", "particles.rolling_model", "coupling.drag", "coupling.drag_correction"})
        covered.insert(key);

    // Every built-in key with choices is one of the above: no list of names is written out anywhere else.
    std::set<std::string> effectSections;
    for (const SectionSchema& section : config::SectionRegistry::instance().sections()) effectSections.insert(section.path);
    for (const SectionSchema& section : configSchema()) {
        if (effectSections.count(section.path)) continue;
        for (const KeySchema& key : section.keys)
            if (!key.validator.choices.empty()) {
                EXPECT_TRUE(covered.count(section.path + "." + key.name)) << section.path << "." << key.name << " has choices of its own";
            }
    }
}

TEST(ConfigChoices, RegistryBackedKeysOfferExactlyTheRegistrysNames) {
    EXPECT_EQ(choicesOf("particles", "contact"), dem::ContactModelRegistry::instance().names());
    EXPECT_EQ(choicesOf("particles", "rolling_model"), dem::RollingModelRegistry::instance().names());
    EXPECT_EQ(choicesOf("coupling", "drag"), coupling::DragLawRegistry::instance().names());
    std::vector<std::string> corrections{kNoDragCorrection};
    for (const std::string& name : coupling::EmmsRegistry::instance().names()) corrections.push_back(name);
    EXPECT_EQ(choicesOf("coupling", "drag_correction"), corrections);
    // The registries hold the models the docs name, and the defaults are among them.
    for (const char* name : {"hertz_mindlin", "linear_spring_dashpot"}) EXPECT_TRUE(dem::ContactModelRegistry::instance().contains(name)) << name;
    for (const char* name : {"cdt", "epsd"}) EXPECT_TRUE(dem::RollingModelRegistry::instance().contains(name)) << name;
    for (const char* name : {"gidaspow", "gidaspow_blend", "ergun", "wen_yu", "di_felice", "beetstra"})
        EXPECT_TRUE(coupling::DragLawRegistry::instance().contains(name)) << name;
    for (const char* name : {"yang2003", "zhang2010", "table"}) EXPECT_TRUE(coupling::EmmsRegistry::instance().contains(name)) << name;
    EXPECT_EQ(std::get<std::string>(*findKey(*findSection("particles"), "contact")->defaultValue), ParticleParams{}.contact);
    EXPECT_EQ(std::get<std::string>(*findKey(*findSection("particles"), "rolling_model")->defaultValue), ParticleParams{}.rollingModel);
    EXPECT_EQ(std::get<std::string>(*findKey(*findSection("coupling"), "drag")->defaultValue), CouplingParams{}.drag);
    EXPECT_EQ(std::get<std::string>(*findKey(*findSection("coupling"), "drag_correction")->defaultValue), kNoDragCorrection);
    // characteristic_velocity applies with the contact laws that need one.
    const auto& condition = findKey(*findSection("particles"), "characteristic_velocity")->appliesWhen;
    ASSERT_TRUE(condition.has_value());
    EXPECT_EQ(condition->values, std::vector<std::string>{"linear_spring_dashpot"});

    // A registered name reads as itself, "none" as no correction, and it reads back through resolvedToml.
    const fs::path dir = testFolder();
    const fs::path file = writeFile(dir, "case.toml",
                                    minimal + "[gas]\n" + particlesBlock + "[coupling]\ndrag_correction = \"none\"\ndrag = \"beetstra\"\n");
    const CaseParams plain = loadConfig(file);
    EXPECT_FALSE(plain.coupling.dragCorrection.has_value());
    EXPECT_EQ(plain.coupling.drag, "beetstra");
    const std::string resolved = resolvedToml(plain);
    EXPECT_THAT(resolved, ::testing::HasSubstr("drag_correction = 'none'"));
    const CaseParams again = loadConfig(writeFile(dir, "resolved.toml", resolved));
    EXPECT_EQ(comparable(again), comparable(plain));
    const CaseParams yang = loadConfig(file, {"coupling.drag_correction=yang2003"});
    EXPECT_EQ(yang.coupling.dragCorrection.value_or("(none)"), "yang2003");
    EXPECT_EQ(comparable(loadConfig(writeFile(dir, "yang.toml", resolvedToml(yang)))), comparable(yang));
    // An unregistered name is refused at reading, with the nearest registered one.
    const std::string message = errorOf(writeFile(dir, "full.toml", fullConfig), {"particles.contact=hooke"});
    EXPECT_THAT(message, ::testing::HasSubstr("unknown name \"hooke\""));
    EXPECT_THAT(message, ::testing::HasSubstr("hertz_mindlin"));
}

// --- bad configs ---------------------------------------------------------------------------------------

TEST(ConfigErrors, MisspelledKeySuggestsNearest) {
    expectBadLine("typo.toml", minimal + particlesBlock + "restitiution = 0.9\n", "restitiution",
                  {"particles.restitiution", "did you mean 'restitution'?"});
}

TEST(ConfigErrors, UnknownSectionSuggestsNearest) {
    expectBadLine("section.toml", minimal + "[gass]\ndensity = 1.2\n", "[gass]", {"[gass]", "did you mean 'gas'?"});
}

TEST(ConfigErrors, EmptyFile) { expectError(writeFile(testFolder(), "empty.toml", ""), 1, {"empty config", "[mesh]"}); }

TEST(ConfigErrors, CommentOnlyFileIsEmpty) {
    expectError(writeFile(testFolder(), "comments.toml", "# nothing here\n\n"), 1, {"empty config"});
}

TEST(ConfigErrors, BinaryFile) {
    const std::string content = std::string("[mesh]\nfile = \"a.geo\"\n") + std::string("\x7f" "ELF\x02\x01\x00\x00\x13", 9);
    expectBadLine("binary.toml", content, "ELF", {"binary"});
}

TEST(ConfigErrors, NonUtf8File) {
    const std::string content = minimal + "[case]\nname = \"\xff\xfe\"\n";
    expectBadLine("latin.toml", content, "name =", {"utf-8"});
}

TEST(ConfigErrors, TruncatedFile) {
    const std::string content = minimal + particlesBlock + "youngs_modulus = 1e7\nrestitution = [0.9,";
    expectBadLine("truncated.toml", content, "restitution = [", {"end-of-file", "truncated"});
}

TEST(ConfigErrors, DuplicateKey) {
    const std::string content = minimal + "[gas]\ndensity = 1.2\nviscosity = 1e-5\ndensity = 1.3\n";
    expectBadLine("duplicate.toml", content, "density = 1.3", {"density"});
}

TEST(ConfigErrors, SyntaxError) {
    const std::string content = minimal + particlesBlock + "youngs_modulus = 1e7 Pa\n";
    const std::string line = "youngs_modulus = 1e7 Pa";
    const std::string column = std::to_string(line.find("Pa") + 1);
    expectBadLine("syntax.toml", content, line, {":" + std::to_string(lineOf(content, line)) + ":" + column + ":"});
}

TEST(ConfigErrors, WrongTypeStringForFloat) {
    expectBadLine("type_string.toml", minimal + "[gas]\ndensity = \"heavy\"\n", "density",
                  {"gas.density", "expected a finite float", "got the string \"heavy\""});
}

TEST(ConfigErrors, WrongTypeIntegerForBoolean) {
    expectBadLine("type_bool.toml", minimal + particlesBlock + "rotation = 1\n", "rotation",
                  {"particles.rotation", "expected a boolean", "got the integer 1"});
}

TEST(ConfigErrors, WrongTypeFloatForInteger) {
    const std::string content = "[mesh]\nfile = \"bed.geo\"\n[particles]\ndiameter = 1e-3\ncount = 1.5\nfill = \"below 0.1\"\n";
    expectBadLine("type_int.toml", content, "count", {"particles.count", "expected an integer", "float 1.5"});
}

TEST(ConfigErrors, WrongVectorLength) {
    const std::string content = minimal + "[boundary.inlet]\ntype = \"velocity_inlet\"\nvelocity = [0, 1.2]\n";
    expectBadLine("vector.toml", content, "velocity =", {"boundary.inlet.velocity", "array of 3 numbers", "array of 2 elements"});
}

TEST(ConfigErrors, NonFiniteFloat) {
    expectBadLine("inf.toml", minimal + "[gas]\nviscosity = inf\n", "viscosity", {"gas.viscosity", "expected a finite float", "inf"});
}

TEST(ConfigErrors, NonTableWhereTableExpected) {
    expectBadLine("not_table.toml", "gas = 3\n" + minimal, "gas = 3", {"gas", "expected a table [gas]", "integer 3"});
}

TEST(ConfigErrors, BoundaryWithoutGroupName) {
    expectBadLine("boundary_flat.toml", minimal + "[boundary]\ntype = \"wall\"\n", "type =",
                  {"boundary.type", "expected a table"});
}

TEST(ConfigErrors, RestitutionAboveOne) {
    expectBadLine("e_above_1.toml", minimal + particlesBlock + "restitution = 1.2\n", "restitution",
                  {"particles.restitution", "0 < restitution <= 1"});
}

TEST(ConfigErrors, PoissonRatioAtHalf) {
    expectBadLine("nu.toml", minimal + particlesBlock + "poisson_ratio = 0.5\n", "poisson_ratio",
                  {"particles.poisson_ratio", "-1 < poisson_ratio < 0.5"});
}

TEST(ConfigErrors, GasDensityZero) {
    expectBadLine("rho_gas.toml", minimal + "[gas]\ndensity = 0\n", "density", {"gas.density", "0 < density", "kg/m3"});
}

TEST(ConfigErrors, ParticleDensityNegative) {
    expectBadLine("rho_p.toml", minimal + particlesBlock + "density = -2500\n", "density = -",
                  {"particles.density", "0 < density"});
}

TEST(ConfigErrors, ScaleFactorBelowOne) {
    expectBadLine("l.toml", minimal + particlesBlock + "[coarse_graining]\nscale_factor = 0.5\n", "scale_factor",
                  {"coarse_graining.scale_factor", "1 <= scale_factor"});
}

TEST(ConfigErrors, DiameterZero) {
    const std::string content = minimal + "[particles]\ndiameter = 0.0\ncount = 10\nfill = \"below 0.1\"\n";
    expectBadLine("d.toml", content, "diameter", {"particles.diameter", "0 < diameter", "[m]"});
}

TEST(ConfigErrors, NegativeTimeStep) {
    expectBadLine("dt.toml", minimal + "[gas]\ndt = -5e-5\n", "dt =", {"gas.dt", "0 < dt"});
}

TEST(ConfigErrors, MinVoidageOne) {
    expectBadLine("eps_min.toml", minimal + "[gas]\n" + particlesBlock + "[coupling]\nmin_voidage = 1.0\n", "min_voidage",
                  {"coupling.min_voidage", "0 < min_voidage < 1"});
}

TEST(ConfigErrors, UnknownContactModel) {
    expectBadLine("model.toml", minimal + particlesBlock + "contact = \"hertz\"\n", "contact",
                  {"particles.contact", "unknown name \"hertz\"", "hertz_mindlin", "linear_spring_dashpot"});
}

TEST(ConfigErrors, UnknownDragLaw) {
    expectBadLine("drag.toml", minimal + "[gas]\n" + particlesBlock + "[coupling]\ndrag = \"gidaspo\"\n", "drag =",
                  {"coupling.drag", "did you mean \"gidaspow\"?", "beetstra"});
}

TEST(ConfigErrors, UnknownBoundaryType) {
    expectBadLine("bc.toml", minimal + "[boundary.top]\ntype = \"outflow\"\n", "type =",
                  {"boundary.top.type", "pressure_outlet"});
}

TEST(ConfigErrors, BadDemDt) {
    expectBadLine("dem_dt.toml", minimal + "[time]\ndem_dt = \"fast\"\n", "dem_dt", {"time.dem_dt", "\"auto\""});
}

TEST(ConfigErrors, MissingMeshFileKey) {
    const std::string content = "[gas]\ndensity = 1.2\n\n[mesh]\nsize = 0.003\n";
    expectBadLine("no_file.toml", content, "[mesh]", {"[mesh]", "'file'"});
}

TEST(ConfigErrors, MissingMeshSection) {
    expectError(writeFile(testFolder(), "no_mesh.toml", "[gas]\ndensity = 1.2\n"), 0, {"[mesh]"});
}

TEST(ConfigErrors, BadMeshExtension) {
    expectBadLine("mesh_ext.toml", "[mesh]\nfile = \"bed.stl\"\n", "file", {"mesh.file", ".geo or .msh"});
}

TEST(ConfigErrors, MissingRequiredParticleKey) {
    const std::string content = minimal + "[particles]\ncount = 10\nfill = \"below 0.1\"\n";
    expectBadLine("no_d.toml", content, "[particles]", {"[particles]", "'diameter'"});
}

TEST(ConfigErrors, VelocityInletWithBothVelocities) {
    const std::string content =
        minimal + "[boundary.inlet]\ntype = \"velocity_inlet\"\nvelocity = [0, 0, 1]\nnormal_velocity = 1.0\n";
    expectBadLine("both.toml", content, "[boundary.inlet]", {"boundary.inlet", "exactly one of 'velocity'"});
}

TEST(ConfigErrors, VelocityInletWithoutVelocity) {
    expectBadLine("neither.toml", minimal + "[boundary.inlet]\ntype = \"velocity_inlet\"\n", "[boundary.inlet]",
                  {"boundary.inlet", "normal_velocity"});
}

TEST(ConfigErrors, MassFlowInletWithoutMassFlow) {
    expectBadLine("mass_flow.toml", minimal + "[boundary.bottom]\ntype = \"mass_flow_inlet\"\n", "[boundary.bottom]",
                  {"[boundary.bottom]", "'mass_flow'"});
}

TEST(ConfigErrors, KeyOfAnotherBoundaryType) {
    expectBadLine("wall_velocity.toml", minimal + "[boundary.walls]\ntype = \"wall\"\nvelocity = [0, 0, 1]\n", "velocity",
                  {"boundary.walls.velocity", "applies only when type is \"velocity_inlet\"", "\"wall\""});
}

TEST(ConfigErrors, SmoothingKeyWithoutSmoothing) {
    expectBadLine("cluster.toml", minimal + "[gas]\n" + particlesBlock + "[coupling]\ncluster_cells = 16\n", "cluster_cells",
                  {"coupling.cluster_cells", "smoothing is \"cell_clusters\""});
}

TEST(ConfigErrors, CouplingNeedsGasAndParticles) {
    expectBadLine("coupling.toml", minimal + particlesBlock + "[coupling]\ndrag = \"ergun\"\n", "[coupling]",
                  {"[coupling]", "needs both a [gas] and a [particles]"});
}

TEST(ConfigErrors, PressureDropNamesUnknownProbe) {
    const std::string content = minimal +
                                "[[output.probe]]\nname = \"p0\"\npoint = [0, 0, 0]\n"
                                "[[output.probe]]\nname = \"p36\"\npoint = [0, 0, 0.36]\n"
                                "[[output.pressure_drop]]\nname = \"bed\"\nfrom = \"p0\"\nto = \"p63\"\n";
    expectBadLine("drop.toml", content, "to = ", {"output.pressure_drop[1].to", "\"p63\"", "did you mean 'p36'?"});
}

TEST(ConfigErrors, DuplicateProbeName) {
    const std::string content = minimal + "[[output.probe]]\nname = \"p0\"\npoint = [0, 0, 0]\n"
                                          "[[output.probe]]\nname = \"p0\"\npoint = [0, 0, 1]\n";
    const fs::path file = writeFile(testFolder(), "probes.toml", content);
    expectError(file, lineOf(content, "[[output.probe]]\nname = \"p0\"\npoint = [0, 0, 1]") + 1,
                {"output.probe[2].name", "duplicate"});
}

TEST(ConfigErrors, StatisticsAfterEnd) {
    expectBadLine("window.toml", minimal + "[time]\nend = 2.0\n[output]\nstatistics_from = 5.0\n", "statistics_from",
                  {"output.statistics_from", "time.end"});
}

TEST(ConfigErrors, RestitutionScalingWithoutPositiveArgument) {
    // e0 = 0.5, l = 10, eps_C = 0: 1 + (0.25 - 1) * 10 = -6.5 <= 0.
    const std::string content = minimal + particlesBlock +
                                "restitution = 0.5\n[coarse_graining]\nscale_factor = 10\ncontact_scaling = \"restitution\"\n"
                                "parcel_voidage = 0.0\n";
    expectBadLine("lu.toml", content, "scale_factor", {"coarse_graining.scale_factor", "<= 0"});
}

TEST(ConfigErrors, BadFillRegion) {
    const std::string content = minimal + "[particles]\ndiameter = 1e-3\ncount = 10\nfill = \"box [0,0,0]\"\n";
    expectBadLine("fill.toml", content, "fill", {"particles.fill", "box [x0,y0,z0] [x1,y1,z1]"});
}

TEST(ConfigErrors, OverlappingEmmsBands) {
    const std::string band = "a = [1, 0, 0, 0]\nb = [0, 0, 0, 0]\nc = [0, 0, 0, 0]\n";
    const std::string content = minimal + "[gas]\n" + particlesBlock + "[coupling]\ndrag_correction = \"table\"\n" +
                                "[[coupling.emms_band]]\nvoidage_min = 0.6\nvoidage_max = 0.8\n" + band +
                                "[[coupling.emms_band]]\nvoidage_min = 0.7\nvoidage_max = 0.9\n" + band;
    const fs::path file = writeFile(testFolder(), "bands.toml", content);
    expectError(file, lineOf(content, "voidage_min = 0.7") - 1, {"coupling.emms_band[2]", "overlaps"});
}

TEST(ConfigErrors, MissingFile) {
    const fs::path file = testFolder() / "absent.toml";
    expectError(file, 0, {"no such file"});
}

TEST(ConfigErrors, FolderWithoutCaseToml) {
    const fs::path dir = testFolder() / "empty_case";
    fs::create_directories(dir);
    const std::string message = errorOf(dir);
    EXPECT_EQ(message.rfind(dir.string(), 0), 0u) << message;
    EXPECT_NE(message.find("no case.toml"), std::string::npos) << message;
}

// Mangled versions of a good config (each line dropped, the file cut at many points, each value replaced
// by a string) either load or throw InputError: never another exception, never a crash.
TEST(ConfigErrors, MangledConfigsOnlyEverThrowInputError) {
    const fs::path dir = testFolder();
    std::vector<std::string> lines;
    std::istringstream stream(fullConfig);
    for (std::string line; std::getline(stream, line);) lines.push_back(line);
    std::vector<std::string> variants;
    for (std::size_t drop = 0; drop < lines.size(); ++drop) {
        std::string text, mangled;
        for (std::size_t i = 0; i < lines.size(); ++i) {
            if (i != drop) text += lines[i] + "\n";
            const auto equals = lines[i].find(" = ");
            mangled += (i == drop && equals != std::string::npos ? lines[i].substr(0, equals) + " = \"x\"" : lines[i]) + "\n";
        }
        variants.push_back(text);
        variants.push_back(mangled);
    }
    for (std::size_t cut = 1; cut < fullConfig.size(); cut += 13) variants.push_back(fullConfig.substr(0, cut));
    int failures = 0;
    for (std::size_t i = 0; i < variants.size(); ++i) {
        const fs::path file = writeFile(dir, "case.toml", variants[i]);
        try {
            loadConfig(file);
        } catch (const InputError& error) {
            ++failures;
            EXPECT_EQ(std::string(error.what()).rfind(file.string() + ":", 0), 0u) << error.what();
        } catch (const std::exception& error) {
            ADD_FAILURE() << "variant " << i << " threw a non-input error: " << error.what() << "\n" << variants[i];
        }
    }
    EXPECT_GT(failures, static_cast<int>(variants.size()) / 2);  // most mangling must be caught
}

TEST(Config, SizeClassesReadInOrderWithTheirSauterMeanAsTheDiameter) {
    // Three sieve fractions by mass: d32 = 1 / Σ (f_i / d_i) for volume fractions.
    const std::string content = minimal +
                                "[particles]\ncount = 1000\nfill = \"below 0.15\"\nsize_distribution = \"classes\"\n"
                                "[[particles.size_class]]\ndiameter = 1.0e-3\nfraction = 0.2\n"
                                "[[particles.size_class]]\ndiameter = 1.5e-3\nfraction = 0.5\n"
                                "[[particles.size_class]]\ndiameter = 2.0e-3\nfraction = 0.3\n";
    const fs::path file = writeFile(testFolder(), "classes.toml", content);
    const CaseParams params = loadConfig(file);
    ASSERT_TRUE(params.particles);
    ASSERT_EQ(params.particles->sizeClasses.size(), 3u);
    EXPECT_EQ(params.particles->sizeClasses[1].diameter, 1.5e-3);
    EXPECT_EQ(params.particles->sizeClasses[2].fraction, 0.3);
    EXPECT_EQ(params.particles->distributionBasis, DistributionBasis::Volume);
    EXPECT_NEAR(params.particles->diameter, 1.0 / (0.2 / 1.0e-3 + 0.5 / 1.5e-3 + 0.3 / 2.0e-3), 1e-15);
    // The resolved config carries the table and loads to the same parameters.
    const std::string resolved = resolvedToml(params);
    EXPECT_NE(resolved.find("[[particles.size_class]]"), std::string::npos) << resolved;
    const CaseParams again = loadConfig(writeFile(testFolder(), "case.toml", resolved));
    EXPECT_EQ(again.particles->sizeClasses, params.particles->sizeClasses);
    EXPECT_EQ(again.particles->diameter, params.particles->diameter);
}

TEST(ConfigErrors, SizeClassFractionsThatDoNotSumToOne) {
    const std::string content = minimal +
                                "[particles]\ncount = 1000\nfill = \"below 0.15\"\nsize_distribution = \"classes\"\n"
                                "[[particles.size_class]]\ndiameter = 1.0e-3\nfraction = 0.2\n"
                                "[[particles.size_class]]\ndiameter = 1.5e-3\nfraction = 0.5\n";
    expectBadLine("sum.toml", content, "fraction = 0.2", {"[[particles.size_class]]", "sum to 0.7", "expected 1"});
}

TEST(ConfigErrors, SizeClassesWithoutATableOrWithADiameterOrARepeatedClass) {
    const std::string head = minimal + "[particles]\ncount = 1000\nfill = \"below 0.15\"\nsize_distribution = \"classes\"\n";
    expectBadLine("empty.toml", head, "size_distribution", {"particles.size_distribution", "[[particles.size_class]]"});
    expectBadLine("diameter.toml", head + "diameter = 1e-3\n[[particles.size_class]]\ndiameter = 1.0e-3\nfraction = 1.0\n",
                  "diameter = 1e-3", {"particles.diameter applies only when", "classes"});
    const std::string repeated = head + "[[particles.size_class]]\ndiameter = 1.0e-3\nfraction = 0.5\n"
                                        "[[particles.size_class]]\ndiameter = 1.0e-3\nfraction = 0.5\n";
    const fs::path file = writeFile(testFolder(), "repeated.toml", repeated);
    expectError(file, lineOf(repeated, "fraction = 0.5\n[[") + 2, {"particles.size_class[2].diameter", "class already"});
    expectBadLine("without.toml", particlesBlock + minimal + "[[particles.size_class]]\ndiameter = 1.0e-3\nfraction = 1.0\n",
                  "[[particles.size_class]]", {"particles.size_class", "applies only when", "classes"});
}

TEST(Config, WallPropertiesReadPerPatchAndRoundTrip) {
    const std::string content = minimal + particlesBlock +
                                "[boundary.walls]\ntype = \"wall\"\nrestitution = 0.6\nfriction = 0.2\n"
                                "youngs_modulus = 2e11\npoisson_ratio = 0.28\nrolling_friction = 0.01\n"
                                "[boundary.inlet]\ntype = \"velocity_inlet\"\nnormal_velocity = 1.0\nfriction = 0.4\n";
    const CaseParams params = loadConfig(writeFile(testFolder(), "walls.toml", content));
    ASSERT_EQ(params.boundaries.size(), 2u);
    const BoundaryParams& inlet = params.boundaries[0];
    const BoundaryParams& walls = params.boundaries[1];
    EXPECT_EQ(walls.name, "walls");
    EXPECT_EQ(walls.wallRestitution, 0.6);
    EXPECT_EQ(walls.wallYoungsModulus, 2e11);
    EXPECT_EQ(walls.wallRollingFriction, 0.01);
    EXPECT_EQ(inlet.wallFriction, 0.4);
    EXPECT_FALSE(inlet.wallRestitution.has_value());
    const CaseParams again = loadConfig(writeFile(testFolder(), "case.toml", resolvedToml(params)));
    ASSERT_EQ(again.boundaries.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_EQ(again.boundaries[k].wallRestitution, params.boundaries[k].wallRestitution);
        EXPECT_EQ(again.boundaries[k].wallFriction, params.boundaries[k].wallFriction);
        EXPECT_EQ(again.boundaries[k].wallRollingFriction, params.boundaries[k].wallRollingFriction);
        EXPECT_EQ(again.boundaries[k].wallYoungsModulus, params.boundaries[k].wallYoungsModulus);
        EXPECT_EQ(again.boundaries[k].wallPoissonRatio, params.boundaries[k].wallPoissonRatio);
    }
}

TEST(ConfigErrors, WallPropertiesOnAnOutletOrWithoutParticles) {
    expectBadLine("outlet.toml", minimal + particlesBlock + "[boundary.top]\ntype = \"pressure_outlet\"\nrestitution = 0.5\n",
                  "restitution", {"boundary.top.restitution applies only when"});
    expectBadLine("no_particles.toml", minimal + "[gas]\n[boundary.walls]\ntype = \"wall\"\nfriction = 0.5\n", "friction",
                  {"boundary.walls.friction", "no [particles] section"});
    expectBadLine("range.toml", minimal + particlesBlock + "[boundary.walls]\ntype = \"wall\"\nrestitution = 1.5\n",
                  "restitution", {"boundary.walls.restitution", "<= 1"});
}

TEST(ConfigErrors, PiScalingWithAContactScalingOrWithoutGas) {
    expectBadLine("pi_contact.toml",
                  minimal + "[gas]\n" + particlesBlock + "[coarse_graining]\nscale_factor = 3\nproperty_scaling = \"pi\"\n"
                                                          "contact_scaling = \"l2\"\n",
                  "contact_scaling", {"coarse_graining.contact_scaling applies only when", "pi"});
    expectBadLine("pi_dem.toml", minimal + particlesBlock + "[coarse_graining]\nscale_factor = 3\nproperty_scaling = \"pi\"\n",
                  "property_scaling", {"coarse_graining.property_scaling", "needs a [gas] section"});
}

TEST(Config, SizeClassScaleFactorsReadAndRoundTrip) {
    const std::string content = minimal +
                                "[particles]\ncount = 1000\nfill = \"below 0.15\"\nsize_distribution = \"classes\"\n"
                                "[[particles.size_class]]\ndiameter = 1.0e-3\nfraction = 0.3\nscale_factor = 6.0\n"
                                "[[particles.size_class]]\ndiameter = 2.0e-3\nfraction = 0.7\n";
    const CaseParams params = loadConfig(writeFile(testFolder(), "own_l.toml", content));
    ASSERT_EQ(params.particles->sizeClasses.size(), 2u);
    EXPECT_EQ(params.particles->sizeClasses[0].scaleFactor, 6.0);
    EXPECT_FALSE(params.particles->sizeClasses[1].scaleFactor.has_value());
    const CaseParams again = loadConfig(writeFile(testFolder(), "case.toml", resolvedToml(params)));
    EXPECT_EQ(again.particles->sizeClasses, params.particles->sizeClasses);
    std::string belowOne = content;
    belowOne.replace(belowOne.find("scale_factor = 6.0"), 18, "scale_factor = 0.5");
    expectBadLine("below_one.toml", belowOne, "scale_factor",
                  {"particles.size_class[1].scale_factor", "1 <= scale_factor"});
}
