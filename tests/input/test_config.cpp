// Bad case configs through the real `cgdem check` : each one exits 1
// with one stderr line "error: case.toml:<line>: ..." that names the key or section and what was
// expected, within a memory and time limit. The good config they are all made from passes, so every
// refusal below is caused by the one thing changed.
#include "TestFolder.hpp"
#include "CliRun.hpp"

using namespace cgdem::inputtest;

namespace {

// Valid with the one-tetrahedron mesh: gas, particles, coarse graining and coupling all present, so that
// every section's keys can be broken one at a time.
const std::string kBase = R"([mesh]
file = "mesh.msh"

[boundary.walls]
type = "wall"

[gas]
density = 1.2
viscosity = 1.8e-5

[particles]
density = 2500
diameter = 0.001
count = 10
fill = "box [0,0,0] [0.1,0.1,0.1]"
poisson_ratio = 0.3
restitution = 0.9

[coarse_graining]
scale_factor = 2.0

[coupling]
drag = "gidaspow"

[time]
end = 0.01
)";

struct BadConfig {
    BadConfig(std::string name, std::string toml, std::string lineNeedle, std::vector<std::string> expected,
              std::string arguments = "")
        : name(std::move(name)), toml(std::move(toml)), lineNeedle(std::move(lineNeedle)), expected(std::move(expected)),
          arguments(std::move(arguments)) {}
    std::string name;
    std::string toml;
    std::string lineNeedle;              // the offending line contains this ("" = the message names no line)
    std::vector<std::string> expected;   // pieces of the message besides "case.toml:<line>:"
    std::string arguments;               // extra command-line words
};

std::ostream& operator<<(std::ostream& out, const BadConfig& bad) { return out << bad.name; }

std::vector<BadConfig> badConfigs() {
    const std::string b = kBase;
    std::string binary = "\x7f" "ELF\x02\x01\x01";
    binary += std::string(3, '\0') + "[mesh]\n";
    std::string latin1 = b;
    latin1.insert(0, "[case]\nname = \"caf\xe9\"\n");
    return {
        // Unknown and misspelled names, with the nearest suggestion.
        {"misspelled_key", replaced(b, "density = 2500", "densty = 2500"), "densty",
         {"unknown key 'particles.densty' in [particles]", "did you mean 'density'?"}},
        {"misspelled_section", replaced(b, "[coupling]", "[couplng]"), "[couplng]",
         {"unknown section [couplng]", "did you mean 'coupling'?"}},
        {"unknown_key_far_from_any", replaced(b, "end = 0.01", "end = 0.01\nxyzzy_plugh = 3"), "xyzzy",
         {"unknown key 'time.xyzzy_plugh' in [time]"}},
        {"misspelled_override", b, "", {"error: --set particles.restitutoin: unknown key 'particles.restitutoin'", "did you mean 'restitution'?"},
         "--set particles.restitutoin=0.5"},
        // Duplicates.
        {"duplicate_key", replaced(b, "count = 10\n", "count = 10\ncount = 20\n"), "count = 20", {"count"}},
        {"duplicate_table", b + "\n[particles]\nseed = 3\n", "[particles]\nseed = 3", {"cannot redefine existing table 'particles'"}},
        // Missing.
        {"missing_required_key", replaced(b, "diameter = 0.001\n", ""), "[particles]", {"[particles]", "'diameter'"}},
        {"missing_mesh_section", replaced(b, "[mesh]\nfile = \"mesh.msh\"\n", ""), "", {"missing required section [mesh]"}},
        {"missing_mesh_file_key", replaced(b, "file = \"mesh.msh\"\n", ""), "[mesh]", {"[mesh]", "'file'"}},
        // Wrong types.
        {"string_for_float", replaced(b, "density = 2500", "density = \"heavy\""), "\"heavy\"",
         {"particles.density", "expected a finite float", "got the string \"heavy\""}},
        {"float_for_integer", replaced(b, "count = 10", "count = 10.5"), "count = 10.5",
         {"particles.count", "expected an integer", "got the float 10.5"}},
        {"integer_for_boolean", replaced(b, "restitution = 0.9", "restitution = 0.9\nrotation = 1"), "rotation",
         {"particles.rotation", "expected a boolean", "got the integer 1"}},
        {"table_for_value", replaced(b, "restitution = 0.9", "restitution = { e = 0.9 }"), "restitution =",
         {"particles.restitution", "got a table"}},
        {"short_vector", b + "[case]\ngravity = [0, -9.81]\n", "gravity", {"case.gravity", "array of 3 numbers"}},
        {"nan_value", replaced(b, "viscosity = 1.8e-5", "viscosity = nan"), "viscosity", {"gas.viscosity", "finite"}},
        // Out of range: e > 1, ν ≥ 0.5, ρ ≤ 0, l < 1, d ≤ 0, a negative count.
        {"restitution_above_one", replaced(b, "restitution = 0.9", "restitution = 1.2"), "restitution",
         {"particles.restitution", "0 < restitution <= 1", "1.2"}},
        {"poisson_ratio_half", replaced(b, "poisson_ratio = 0.3", "poisson_ratio = 0.5"), "poisson_ratio",
         {"particles.poisson_ratio", "-1 < poisson_ratio < 0.5"}},
        {"particle_density_zero", replaced(b, "density = 2500", "density = 0"), "density = 0",
         {"particles.density", "0 < density"}},
        {"particle_density_negative", replaced(b, "density = 2500", "density = -2500"), "density = -2500",
         {"particles.density", "0 < density"}},
        {"gas_density_zero", replaced(b, "density = 1.2", "density = 0.0"), "density = 0.0", {"gas.density", "0 < density"}},
        {"scale_factor_below_one", replaced(b, "scale_factor = 2.0", "scale_factor = 0.5"), "scale_factor",
         {"coarse_graining.scale_factor", "1 <= scale_factor"}},
        {"diameter_zero", replaced(b, "diameter = 0.001", "diameter = 0"), "diameter", {"particles.diameter", "0 < diameter"}},
        {"diameter_negative", replaced(b, "diameter = 0.001", "diameter = -0.001"), "diameter",
         {"particles.diameter", "0 < diameter"}},
        {"count_negative", replaced(b, "count = 10", "count = -1"), "count", {"particles.count"}},
        // Unknown model names.
        {"unknown_contact_model", replaced(b, "restitution = 0.9", "restitution = 0.9\ncontact = \"hooke\""), "hooke",
         {"particles.contact", "unknown name \"hooke\"", "hertz_mindlin", "linear_spring_dashpot"}},
        {"misspelled_drag_law", replaced(b, "drag = \"gidaspow\"", "drag = \"gidaspov\""), "gidaspov",
         {"coupling.drag", "did you mean \"gidaspow\"?"}},
        // Combinations refused with the reason.
        {"sequential_scheme_with_gradient_velocity", b, "",
         {"coupling.scheme = \"sequential\" takes the gas velocity of the parcel's cell", "gas_velocity_at_parcel = \"cell\""},
         "--set coupling.scheme=sequential --set coupling.gas_velocity_at_parcel=gradient"},
        {"unknown_turbulence_model", replaced(b, "viscosity = 1.8e-5", "viscosity = 1.8e-5\nturbulence = \"les\""), "les",
         {"gas.turbulence", "laminar"}},
        {"unknown_boundary_type", replaced(b, "type = \"wall\"", "type = \"door\""), "door",
         {"boundary.walls.type", "unknown name \"door\"", "pressure_outlet"}},
        // Boundaries against the mesh's physical groups.
        {"boundary_names_missing_group", b + "\n[boundary.side]\ntype = \"wall\"\n", "[boundary.side]",
         {"[boundary.side] names no physical surface group of mesh.msh", "its groups are: walls"}},
        {"group_without_boundary_condition", replaced(b, "[boundary.walls]\ntype = \"wall\"\n", ""), "",
         {"mesh group 'walls' of mesh.msh (4 faces) has no boundary condition", "[boundary.walls]"}},
        // Broken files.
        {"empty_file", "", "", {"empty config", "[mesh]"}},
        {"comments_only", "# nothing\n\n", "", {"empty config"}},
        {"binary_file", binary, "ELF", {"binary file (NUL byte)"}},
        {"not_utf8", latin1, "caf", {"utf-8"}},
        {"truncated_in_array", b.substr(0, b.find("0.1,0.1,0.1]")) , "fill", {"truncated"}},
        {"truncated_in_string", b.substr(0, b.find("gidaspow") + 3), "drag", {"truncated"}},
        {"syntax_error", replaced(b, "count = 10", "count == 10"), "count ==", {}},
    };
}

class BadConfigTest : public ::testing::TestWithParam<BadConfig> {};

TEST_P(BadConfigTest, ExitsOneNamingTheLineAndKey) {
    const BadConfig& bad = GetParam();
    const fs::path dir = makeCase("config_" + bad.name, bad.toml);
    const fs::path file = dir / "case.toml";
    std::vector<std::string> expected = bad.expected;
    if (!bad.lineNeedle.empty())
        expected.insert(expected.begin(), file.string() + ":" + std::to_string(lineOf(bad.toml, bad.lineNeedle)) + ":");
    else if (bad.arguments.empty())
        expected.insert(expected.begin(), file.string() + ":");
    const Outcome outcome = runCgdem("check " + shellQuote(dir.string()) + " " + bad.arguments);
    expectRefused(outcome, expected, bad.name);
    EXPECT_EQ(outcome.out, "") << bad.name << ": nothing may be printed on stdout for a refused case";
}

INSTANTIATE_TEST_SUITE_P(Battery, BadConfigTest, ::testing::ValuesIn(badConfigs()),
                         [](const ::testing::TestParamInfo<BadConfig>& info) { return info.param.name; });

} // namespace

TEST(GoodConfig, TheBaseOfTheBatteryPasses) {
    const fs::path dir = makeCase("config_good", kBase);
    const Outcome outcome = runCgdem("check " + shellQuote(dir.string()));
    EXPECT_EQ(outcome.exitCode, 0) << outcome.err;
    EXPECT_THAT(outcome.out, ::testing::HasSubstr("mesh "));
}

TEST(BadConfigFile, MissingFolderOrFileOrCaseToml) {
    const fs::path none = cgdem::test::testFolder() / "config_does_not_exist";
    fs::remove_all(none);
    expectRefused(runCgdem("check " + shellQuote(none.string())), {none.string() + ":", "no such file"}, "missing path");
    const fs::path folder = cgdem::test::testFolder() / "config_folder_without_toml";
    fs::create_directories(folder);
    expectRefused(runCgdem("check " + shellQuote(folder.string())), {folder.string() + ":", "no case.toml"}, "folder");
    const fs::path tomlFolder = cgdem::test::testFolder() / "config_toml_is_folder.toml";
    fs::create_directories(tomlFolder);
    expectRefused(runCgdem("check " + shellQuote(tomlFolder.string())), {tomlFolder.string() + ":"}, "case.toml folder");
}

TEST(BadConfigFile, HugeFileIsRefusedWithoutReadingIt) {
    // A mesh or a log passed by mistake: refused from its size, not slurped (sparse file: no disk used).
    const fs::path dir = cgdem::test::testFolder() / "config_huge";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path file = dir / "case.toml";
    { std::ofstream(file) << "[mesh]\n"; }
    fs::resize_file(file, std::uintmax_t{3} << 30);
    const Outcome outcome = runCgdem("check " + shellQuote(file.string()), {.seconds = 20, .virtualMemoryKiB = 1L << 20});
    expectRefused(outcome, {file.string() + ":", "too large for a case config"}, "3 GiB config");
    fs::remove(file);
}

TEST(BadConfigFile, EveryCommandRefusesTheSameBadConfig) {
    const std::string toml = replaced(kBase, "restitution = 0.9", "restitution = 1.5");
    const fs::path dir = makeCase("config_every_command", toml);
    const std::string where = (dir / "case.toml").string() + ":" + std::to_string(lineOf(toml, "restitution")) + ":";
    const std::string out = " --out " + shellQuote((dir / "out").string());
    for (const auto& [command, options] : std::vector<std::pair<std::string, std::string>>{
             {"check", ""}, {"graph", ""}, {"mesh", out}, {"run", " --quiet" + out}}) {
        const Outcome outcome = runCgdem(command + " " + shellQuote(dir.string()) + options);
        expectRefused(outcome, {where, "particles.restitution"}, command);
    }
    const Outcome study = runCgdem("study " + shellQuote(dir.string()) + " --vary particles.friction=0.1,0.2 --out " +
                                   shellQuote((dir / "study").string()));
    expectRefused(study, {where, "particles.restitution"}, "study");
}
