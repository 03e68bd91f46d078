// `cgdem study`: the cartesian product of --vary values, one row per variant with cost and errors against
// the reference recomputed here from each variant's summary.json, a failed variant as a row with its
// error, the PNG plot; variants as child processes, one of them failing.
#include "TestFolder.hpp"
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include <fmt/format.h>

#include "RunTestEffect.hpp"
#include "io/CaseRun.hpp"
#include "io/Config.hpp"
#include "io/Study.hpp"
#include "io/SummaryJson.hpp"
#include "mesh/InputError.hpp"
#include "CgdemProcess.hpp"

using namespace cgdem;
namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace {
using cgdem::test::readWholeFile;


// study.csv rows as maps column -> text (no quoted commas in these tests except the status column).
std::vector<std::map<std::string, std::string>> readStudy(const fs::path& path) {
    std::ifstream in(path);
    std::string line;
    auto split = [](const std::string& text) {
        std::vector<std::string> out;
        std::string cell;
        bool quoted = false;
        for (const char c : text) {
            if (c == '"') quoted = !quoted;
            else if (c == ',' && !quoted) out.push_back(cell), cell.clear();
            else cell += c;
        }
        out.push_back(cell);
        return out;
    };
    std::getline(in, line);
    const auto header = split(line);
    std::vector<std::map<std::string, std::string>> rows;
    while (std::getline(in, line)) {
        const auto cells = split(line);
        std::map<std::string, std::string> row;
        for (std::size_t c = 0; c < header.size() && c < cells.size(); ++c) row[header[c]] = cells[c];
        rows.push_back(row);
    }
    return rows;
}

bool isPng(const fs::path& path) { return readWholeFile(path).rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

} // namespace

TEST(Study, VaryParsingAndCartesianProduct) {
    const auto axis = io::parseVary("coarse_graining.scale_factor=2,3,4");
    EXPECT_EQ(axis.key, "coarse_graining.scale_factor");
    EXPECT_THAT(axis.values, ::testing::ElementsAre("2", "3", "4"));
    EXPECT_THROW(io::parseVary("scale_factor"), InputError);
    EXPECT_THROW(io::parseVary("a=1,,2"), InputError);
    const auto variants = io::studyVariants({io::parseVary("a.x=1,2"), io::parseVary("b.y=p,q,r")});
    ASSERT_EQ(variants.size(), 6u);
    EXPECT_EQ(variants[0].label, "x=1 y=p");
    EXPECT_EQ(variants[5].label, "x=2 y=r");
    EXPECT_EQ(variants[1].settings[1], (std::pair<std::string, std::string>{"b.y", "q"}));
    EXPECT_THROW(io::studyVariants({io::parseVary("a=1"), io::parseVary("a=2")}), InputError);
}

TEST(Study, TableErrorsAndPlotFromTheVariantsSummaries) {
    const fs::path folder = runtest::writeTestCase(cgdem::test::testFolder() / "library",
        "[output]\nvtk_interval = 0\n\n[[output.probe]]\nname = \"low\"\npoint = [0.01, 0.04, 0.03]\n\n"
        "[[output.probe]]\nname = \"high\"\npoint = [0.03, 0.01, 0.17]\n\n"
        "[[output.pressure_drop]]\nname = \"bed\"\nfrom = \"low\"\nto = \"high\"\n");
    const auto registry = runtest::testRegistry();
    io::StudyOptions options;
    options.casePath = folder;
    options.axes = {io::parseVary("gas.dt=0.002,0.001,0.0005")};
    options.reference = "0.001";
    options.outDir = folder / "study";
    options.quiet = true;
    fs::remove_all(options.outDir);
    // In-process variants with the test effect (the child-process runner is exercised by the CLI test).
    const io::VariantRunner runner = [&](const io::StudyVariant& variant, const fs::path& out) {
        std::vector<std::string> overrides;
        for (const auto& [key, value] : variant.settings) overrides.push_back(key + "=" + value);
        io::RunOptions run;
        run.quiet = true;
        run.outDir = out;
        run.registry = &registry;
        io::runCase(io::loadConfig(folder, overrides), run);
        return io::VariantOutcome{};
    };
    const io::StudyResult result = io::runStudy(options, runner);
    EXPECT_EQ(result.failedVariants, 0);
    const auto rows = readStudy(options.outDir / "study.csv");
    ASSERT_EQ(rows.size(), 3u);
    const auto ref = io::SummaryJson::read(options.outDir / "dt-0.001" / "summary.json");
    for (const auto& row : rows) {
        const std::string value = row.at("variant").substr(row.at("variant").find('=') + 1);
        const auto s = io::SummaryJson::read(options.outDir / ("dt-" + value) / "summary.json");
        EXPECT_EQ(row.at("status"), "ok");
        EXPECT_EQ(row.at("reference"), value == "0.001" ? "yes" : "no");
        const double speedUp = ref.at("wall_time_s").get<double>() / s.at("wall_time_s").get<double>();
        EXPECT_NEAR(std::stod(row.at("speed_up")), speedUp, 1e-3 * speedUp);
        auto relative = [](double a, double b) { return std::abs(a - b) / std::abs(b); };
        const double h = relative(s.at("bed.mean_height_m").get<double>(), ref.at("bed.mean_height_m").get<double>());
        EXPECT_NEAR(std::stod(row.at("h_mean_rel")), h, 1e-5 * h + 1e-300);
        const double hr = relative(s.at("bed.rms_height_m").get<double>(), ref.at("bed.rms_height_m").get<double>());
        EXPECT_NEAR(std::stod(row.at("h_rms_rel")), hr, 1e-5 * hr + 1e-300);
        const double drop = relative(s.at("pressure").at("bed").at("std_pa").get<double>(), ref.at("pressure").at("bed").at("std_pa").get<double>());
        EXPECT_NEAR(std::stod(row.at("bed_std_rel")), drop, 1e-5 * drop + 1e-300);
        const auto eps = s.at("voidage_profile.voidage"), epsRef = ref.at("voidage_profile.voidage");
        double squares = 0.0;
        for (std::size_t k = 0; k < epsRef.size(); ++k) squares += std::pow(eps[k].get<double>() - epsRef[k].get<double>(), 2);
        const double l2 = std::sqrt(squares / epsRef.size());
        EXPECT_NEAR(std::stod(row.at("voidage_l2")), l2, 1e-5 * l2 + 1e-300);
        if (value == "0.001") EXPECT_EQ(std::stod(row.at("h_mean_rel")), 0.0);
        else EXPECT_GT(h + hr + l2, 0.0);   // different step counts give different statistics
        EXPECT_TRUE(row.count("low_mean_rel") && row.count("high_std_rel"));
    }
    const std::string md = readWholeFile(options.outDir / "study.md");
    EXPECT_THAT(md, HasSubstr("| dt=0.001 (reference) | ok |"));
    EXPECT_THAT(md, HasSubstr("| dt=0.0005 | ok |"));
    EXPECT_TRUE(result.plotWritten) << result.plotMessage;
    EXPECT_TRUE(isPng(options.outDir / "study.png"));
    EXPECT_THAT([&] { options.reference = "0.003"; io::runStudy(options, runner); },
                ::testing::ThrowsMessage<InputError>(HasSubstr("--reference '0.003': not one of the variants")));

    // A finished run as the reference: row 0 is read, not run, and the variants' errors are against it
    // (here the same errors as above, the runs being deterministic).
    io::StudyOptions later = options;
    later.reference.reset();
    later.referenceRun = options.outDir / "dt-0.001";
    later.axes = {io::parseVary("gas.dt=0.0005")};
    later.outDir = folder / "later_study";
    fs::remove_all(later.outDir);
    int runs = 0;
    const io::VariantRunner countingRunner = [&](const io::StudyVariant& variant, const fs::path& out) { ++runs; return runner(variant, out); };
    io::runStudy(later, countingRunner);
    EXPECT_EQ(runs, 1);
    const auto laterRows = readStudy(later.outDir / "study.csv");
    ASSERT_EQ(laterRows.size(), 2u);
    EXPECT_EQ(laterRows[0].at("reference"), "yes");
    EXPECT_EQ(laterRows[0].at("variant"), "run " + later.referenceRun->generic_string());
    EXPECT_EQ(std::stod(laterRows[0].at("h_mean_rel")), 0.0);
    EXPECT_EQ(laterRows[1].at("reference"), "no");
    for (const auto& row : rows) {
        if (row.at("variant") != "dt=0.0005") continue;
        for (const char* column : {"h_mean_rel", "h_rms_rel", "bed_mean_rel", "voidage_l2"})
            EXPECT_EQ(laterRows[1].at(column), row.at(column)) << column;
    }
    const double laterSpeedUp = ref.at("wall_time_s").get<double>() /
        io::SummaryJson::read(later.outDir / "dt-0.0005" / "summary.json").at("wall_time_s").get<double>();
    EXPECT_NEAR(std::stod(laterRows[1].at("speed_up")), laterSpeedUp, 1e-3 * laterSpeedUp);
    later.reference = "0.0005";
    EXPECT_THAT([&] { io::runStudy(later, countingRunner); },
                ::testing::ThrowsMessage<InputError>(HasSubstr("--reference and --reference-run exclude each other")));
    later.reference.reset();
    later.referenceRun = folder / "no_such_run";
    EXPECT_THAT([&] { io::runStudy(later, countingRunner); },
                ::testing::ThrowsMessage<InputError>(HasSubstr("no_such_run/summary.json")));
}

TEST(Study, ChildProcessVariantsWithAFailedOne) {
    // The child-process runner with a stand-in executable (this build's `cgdem run` cannot yet run a
    // scene: no effect publishes a time step): it checks the command line it is given, writes a summary
    // whose bed height is the varied value, and fails like `cgdem run` on bad input for restitution 1.5.
    const fs::path folder = cgdem::test::testFolder() / "child";
    fs::remove_all(folder);
    fs::create_directories(folder);
    const fs::path fake = folder / "fake_cgdem.sh";
    std::ofstream(fake) << R"SH(#!/bin/sh
[ "$1" = run ] || { echo "error: expected run, got $1" >&2; exit 1; }
shift 2
out=""; e=""; progress=0
while [ $# -gt 0 ]; do
  case $1 in
    --set) e=${2#particles.restitution=}; shift 2;;
    --out) out=$2; shift 2;;
    --progress-interval) progress=1; shift 2;;
    *) shift;;
  esac
done
[ $progress = 1 ] || { echo "error: expected --progress-interval" >&2; exit 1; }
if [ "$e" = 1.5 ]; then echo "error: case.toml:12: particles.restitution = 1.5: expected 0 < value <= 1 [-]" >&2; exit 1; fi
printf '{"wall_time_s": 2.0, "parcels": 12, "time": {"dt_dem_s": 1e-5}, "bed": {"mean_height_m": %s, "rms_height_m": 0.01}, "pressure": {"bed": {"mean_pa": 100.0, "std_pa": 5.0}}}\n' "$e" > "$out/summary.json"
)SH";
    fs::permissions(fake, fs::perms::owner_all);
    io::StudyOptions options;
    options.casePath = folder;
    options.axes = {io::parseVary("particles.restitution=0.5,0.8,1.5")};
    options.reference = "0.8";
    options.outDir = folder / "study";
    options.executable = fake;
    options.quiet = true;
    const io::StudyResult result = io::runStudy(options);
    EXPECT_EQ(result.failedVariants, 1);
    const auto rows = readStudy(options.outDir / "study.csv");
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0].at("status"), "ok");
    EXPECT_EQ(rows[1].at("reference"), "yes");
    EXPECT_EQ(std::stod(rows[0].at("parcels")), 12.0);
    EXPECT_EQ(std::stod(rows[0].at("dt_dem_s")), 1e-5);
    EXPECT_EQ(std::stod(rows[0].at("speed_up")), 1.0);
    EXPECT_NEAR(std::stod(rows[0].at("h_mean_rel")), std::abs(0.5 - 0.8) / 0.8, 1e-6);
    EXPECT_EQ(std::stod(rows[0].at("bed_std_rel")), 0.0);
    EXPECT_EQ(rows.at(0).count("voidage_l2"), 0u);   // the reference has no profile
    EXPECT_THAT(rows[2].at("status"), HasSubstr("failed (exit 1): error: case.toml:12: particles.restitution = 1.5"));
    EXPECT_EQ(rows[2].at("h_mean_rel"), "");
    EXPECT_THAT(readWholeFile(options.outDir / "study.md"), HasSubstr("1 of 3 variants failed"));
    EXPECT_TRUE(isPng(options.outDir / "study.png")) << result.plotMessage;
}

// study.md and study.csv give every quantity's value beside its relative error, and no relative error where
// the reference's value is its own noise: a tap at the outlet's fixed pressure (0.01 Pa of a 400 Pa bed) or
// a mean within two standard errors of zero.
TEST(Study, AbsoluteValuesBesideErrorsAndNoErrorOfAQuantityAtItsNoise) {
    const fs::path folder = cgdem::test::testFolder();
    io::StudyOptions options;
    options.casePath = folder / "case.toml";
    options.axes = {io::parseVary("gas.dt=0.001,0.002")};
    options.outDir = folder / "study";
    options.quiet = true;
    const io::VariantRunner runner = [&](const io::StudyVariant& variant, const fs::path& out) {
        const bool reference = variant.settings[0].second == "0.001";
        io::SummaryJson s;
        s.set("wall_time_s", reference ? 10.0 : 5.0);
        s.set("bed.mean_height_m", reference ? 0.040 : 0.044);
        s.set("bed.rms_height_m", 0.007);
        s.set({"pressure", "bed", "mean_pa"}, reference ? 400.0 : 380.0);
        s.set({"pressure", "bed", "std_pa"}, 80.0);
        s.set({"pressure", "top", "mean_pa"}, reference ? 0.012 : 0.018);
        s.set({"pressure", "top", "std_pa"}, reference ? 0.03 : 0.02);
        s.set({"pressure", "swing", "mean_pa"}, reference ? 3.0 : 9.0);   // a mean within 2 SE of zero
        s.set({"pressure", "swing", "std_pa"}, 50.0);
        s.set({"results", "bed", "height", "standard_error_m"}, 0.002);
        s.set({"results", "pressure_drops", "bed", "standard_error_pa"}, 20.0);
        s.set({"results", "pressure_taps", "top", "standard_error_pa"}, 0.006);
        s.set({"results", "pressure_taps", "swing", "standard_error_pa"}, 2.0);
        s.write(out / "summary.json");
        return io::VariantOutcome{};
    };
    io::runStudy(options, runner);
    const auto rows = readStudy(options.outDir / "study.csv");
    ASSERT_EQ(rows.size(), 2u);
    const auto& other = rows[1];
    EXPECT_EQ(std::stod(other.at("h_mean_m")), 0.044);
    EXPECT_NEAR(std::stod(other.at("h_mean_rel")), 0.1, 1e-12);
    EXPECT_EQ(std::stod(other.at("bed_mean_pa")), 380.0);
    EXPECT_NEAR(std::stod(other.at("bed_mean_rel")), 0.05, 1e-12);
    EXPECT_EQ(std::stod(other.at("top_mean_pa")), 0.018);
    EXPECT_EQ(other.at("top_mean_rel"), "n/a (reference ≈ noise)");   // 0.012 Pa < 1e-4 of 400 Pa
    EXPECT_EQ(other.at("top_std_rel"), "n/a (reference ≈ noise)");
    EXPECT_EQ(other.at("swing_mean_rel"), "n/a (reference ≈ noise)");   // 3 Pa within 2 x 2 Pa
    EXPECT_NEAR(std::stod(other.at("swing_std_rel")), 0.0, 1e-12);      // 50 Pa is well above its noise
    const std::string md = readWholeFile(options.outDir / "study.md");
    EXPECT_THAT(md, HasSubstr("| 380 | 0.05 |"));
    EXPECT_THAT(md, HasSubstr("n/a (reference ≈ noise)"));
}
