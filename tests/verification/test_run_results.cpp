// The results block at the end of a run (io/RunResults.hpp) and the plausibility checks, through the real
// binary: every figure of the block recomputed here from probes.csv, the last parcel file and the config;
// the gas step refused at start-up above an inlet Courant number of 1 (and accepted with force_dt, and the
// working step without a warning); the statistics window outside the run and a restart before its end.
#include "CgdemProcess.hpp"
#include "TestFolder.hpp"
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include "io/RunResults.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace {

const fs::path kDemo = fs::path(CGDEM_SOURCE_DIR) / "cases" / "demo";
const fs::path kCylinder = fs::path(CGDEM_SOURCE_DIR) / "cases" / "cylinder";

nlohmann::json readJson(const fs::path& path) {
    nlohmann::json j;
    std::ifstream(path) >> j;
    return j;
}

std::map<std::string, std::vector<double>> readCsv(const fs::path& path) {
    std::map<std::string, std::vector<double>> columns;
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> names;
    for (std::stringstream header(line); std::getline(header, line, ',');) names.push_back(line);
    while (std::getline(in, line)) {
        std::stringstream fields(line);
        for (std::size_t k = 0; k < names.size() && std::getline(fields, line, ','); ++k) columns[names[k]].push_back(std::stod(line));
    }
    return columns;
}

// Mean, population std and the batch-means standard error with 10 batches, written out independently.
struct Figures {
    double mean = 0, std = 0, se = 0;
};
Figures figuresOf(const std::vector<double>& x) {
    Figures f;
    const auto n = static_cast<double>(x.size());
    for (double v : x) f.mean += v / n;
    for (double v : x) f.std += (v - f.mean) * (v - f.mean) / n;
    f.std = std::sqrt(f.std);
    const std::size_t size = x.size() / 10, skip = x.size() - 10 * size;
    double means[10] = {}, grand = 0;
    for (int b = 0; b < 10; ++b) {
        for (std::size_t k = 0; k < size; ++k) means[b] += x[skip + b * size + k] / static_cast<double>(size);
        grand += means[b] / 10;
    }
    for (double m : means) f.se += (m - grand) * (m - grand) / 9.0;
    f.se = std::sqrt(f.se / 10.0);
    return f;
}

} // namespace

TEST(RunResults, EveryFigureOfTheBlockFollowsFromProbesParcelsAndConfig) {
    const fs::path out = cgdem::test::testFolder() / "demo";
    fs::remove_all(out);
    std::string log;
    ASSERT_EQ(cgdem::test::runCgdem("run " + kDemo.string() + " --end 0.1 --threads 2 --set output.statistics_from=0.05 --out " +
                                        out.string(), log, 300), 0) << log;
    const nlohmann::json r = readJson(out / "summary.json").at("results");
    EXPECT_THAT(log, HasSubstr("results over 0.05-0.1 s"));
    EXPECT_THAT(log, HasSubstr("pressure drop bed:"));
    EXPECT_THAT(log, HasSubstr("warnings: none"));

    // probes.csv over the window t >= 0.05 s.
    const auto csv = readCsv(out / "probes.csv");
    std::vector<double> drop, height;
    for (std::size_t k = 0; k < csv.at("time_s").size(); ++k)
        if (csv.at("time_s")[k] >= 0.05 - 1e-12) drop.push_back(csv.at("bed_pa")[k]), height.push_back(csv.at("bed_height_m")[k]);
    ASSERT_GE(drop.size(), 100u);
    EXPECT_EQ(r.at("samples").get<std::size_t>(), drop.size());
    const Figures d = figuresOf(drop), h = figuresOf(height);
    const auto& bed = r.at("pressure_drops").at("bed");
    EXPECT_NEAR(bed.at("mean_pa").get<double>(), d.mean, 1e-9 * std::abs(d.mean));
    EXPECT_NEAR(bed.at("std_pa").get<double>(), d.std, 1e-9 * d.std);
    EXPECT_NEAR(bed.at("standard_error_pa").get<double>(), d.se, 1e-9 * d.se);
    EXPECT_NEAR(r.at("bed").at("height").at("mean_m").get<double>(), h.mean, 1e-12);
    EXPECT_NEAR(r.at("bed").at("height").at("rms_m").get<double>(), h.std, 1e-9 * h.std);

    // The bed's weight per area from the last parcel file and the config (2523 kg/m3 glass; the 50 mm
    // square inlet; taps at z = 2.5 and 197.5 mm in air of 1.2 kg/m3).
    auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    reader->SetFileName((out / "parcels_000004.vtp").c_str());
    reader->Update();
    vtkDataArray* mass = reader->GetOutput()->GetPointData()->GetArray("mass");
    ASSERT_NE(mass, nullptr);
    double solids = 0.0;
    for (vtkIdType i = 0; i < mass->GetNumberOfTuples(); ++i) solids += mass->GetComponent(i, 0);
    const double area = 0.05 * 0.05, weightPerArea = solids * 9.81 / area, head = 1.2 * 9.81 * (0.1975 - 0.0025);
    EXPECT_NEAR(r.at("bed").at("weight_per_area_pa").get<double>(), weightPerArea, 1e-9 * weightPerArea);
    EXPECT_NEAR(bed.at("weight_per_area_plus_head_pa").get<double>(), weightPerArea + head, 1e-9 * weightPerArea);
    EXPECT_NEAR(bed.at("mean_over_expected").get<double>(), d.mean / (weightPerArea + head), 1e-9);
    EXPECT_NEAR(r.at("bed").at("voidage").get<double>(), 1.0 - solids / 2523.0 / (area * h.mean), 1e-9);
    // U/U_mf: 1.3 m/s over Wen & Yu's U_mf of the 1.52 mm primaries.
    const double ar = std::pow(1.52e-3, 3) * 1.2 * (2523.0 - 1.2) * 9.81 / (1.8e-5 * 1.8e-5);
    const double umf = (std::sqrt(33.7 * 33.7 + 0.0408 * ar) - 33.7) * 1.8e-5 / (1.2 * 1.52e-3);
    EXPECT_NEAR(r.at("fluidization").at("u_over_u_mf").get<double>(), 1.3 / umf, 1e-9);
    // Parcels and the gas imbalance as the rest of the summary has them.
    const nlohmann::json summary = readJson(out / "summary.json");
    EXPECT_EQ(r.at("parcels").at("in_domain").get<long>(), mass->GetNumberOfTuples());
    EXPECT_EQ(r.at("parcels").at("inserted"), summary.at("conservation").at("parcels_inserted"));
    EXPECT_EQ(r.at("parcels").at("lost"), summary.at("conservation").at("parcels_lost"));
    EXPECT_EQ(r.at("gas_mass_imbalance_rel"), summary.at("conservation").at("gas_mass_imbalance_rel"));
    EXPECT_TRUE(summary.at("warnings").empty()) << summary.at("warnings");
}

TEST(RunResults, BatchMeansNeedTwentySamples) {
    std::vector<double> few(19, 1.0), enough(20, 1.0);
    enough[0] = 3.0;
    EXPECT_FALSE(cgdem::io::batchMeanStatistics(few).standardError);
    const auto s = cgdem::io::batchMeanStatistics(enough);
    ASSERT_TRUE(s.standardError);
    // Batches of 2: the first holds the 3, its mean 2 against nine of 1: sd of the means = sqrt(0.1), over sqrt(10).
    EXPECT_NEAR(*s.standardError, std::sqrt(0.1) / std::sqrt(10.0), 1e-12);
}

// The user's mistake of issue "a wrong answer with exit 0": a gas step 40 times the working one.
TEST(PlausibilityChecks, GasStepFarAboveTheInletCourantLimitIsRefusedNamingTheKey) {
    std::string out;
    EXPECT_EQ(cgdem::test::runCgdem("check " + kCylinder.string() + " --set gas.dt=1e-2", out), 1) << out;
    // 1.1 m/s x 0.01 s over the mean cell size (2.87e-4 m3 / 1920)^(1/3) = 5.31 mm: 2.07.
    EXPECT_THAT(out, HasSubstr("gas.dt = 0.01 s: the inlet Courant number is 2.07"));
    EXPECT_THAT(out, HasSubstr("set gas.dt <= 0.00482 s, or gas.force_dt = true"));
    const fs::path folder = cgdem::test::testFolder();
    out.clear();
    EXPECT_EQ(cgdem::test::runCgdem("run " + kCylinder.string() + " --set gas.dt=1e-2 --end 0.01 --quiet --out " +
                                        (folder / "refused").string(), out), 1) << out;
    EXPECT_THAT(out, HasSubstr("gas.dt = 0.01 s"));
    // Just below the limit (inlet Courant 0.93) and with force_dt it starts.
    out.clear();
    EXPECT_EQ(cgdem::test::runCgdem("check " + kCylinder.string() + " --set gas.dt=4.5e-3", out), 0) << out;
    out.clear();
    EXPECT_EQ(cgdem::test::runCgdem("check " + kCylinder.string() + " --set gas.dt=5e-3", out), 1) << out;
    out.clear();
    EXPECT_EQ(cgdem::test::runCgdem("check " + kCylinder.string() + " --set gas.dt=1e-2 --set gas.force_dt=true", out), 0) << out;
}

TEST(PlausibilityChecks, StatisticsWindowAfterTheEndIsAWarningAndARestartBeforeItsCheckpointIsRefused) {
    const fs::path folder = cgdem::test::testFolder();
    std::string out;
    ASSERT_EQ(cgdem::test::runCgdem("run " + kDemo.string() + " --end 0.01 --threads 1 --out " + (folder / "short").string(), out),
              0) << out;
    EXPECT_THAT(out, HasSubstr("warning: output.statistics_from = 0.4 s is not before the run's end 0.01 s"));
    const nlohmann::json summary = readJson(folder / "short" / "summary.json");
    ASSERT_EQ(summary.at("warnings").size(), 1u);
    EXPECT_THAT(summary.at("warnings")[0].get<std::string>(), HasSubstr("output.statistics_from"));
    out.clear();
    EXPECT_EQ(cgdem::test::runCgdem("run " + kDemo.string() + " --end 0.005 --quiet --restart " +
                                        (folder / "short" / "checkpoint_a.bin").string() + " --out " + (folder / "again").string(), out),
              1) << out;
    EXPECT_THAT(out, HasSubstr("the checkpoint is at t = 0.01 s, after the run's end 0.005 s"));
}

// A fill region that cannot hold the parcels: the message names the file and line of the key, says what the
// region is (a `below` fill is no box) and how much of a box sticking out of a curved mesh is usable.
TEST(PlausibilityChecks, FillErrorsNameTheLineAndTheShareOfTheRegionInsideTheMesh) {
    const fs::path folder = cgdem::test::testFolder();
    std::string toml = cgdem::test::readWholeFile(kCylinder / "case.toml");
    const std::string fill = "fill = \"below 0.14\"";
    ASSERT_NE(toml.find(fill), std::string::npos);
    toml.replace(toml.find(fill), fill.size(), "fill = \"box [-0.025, -0.025, 0] [0.025, 0.025, 0.03]\"");
    toml.replace(toml.find("\"cylinder.geo\""), 14, "\"" + (kCylinder / "cylinder.geo").string() + "\"");
    std::ofstream(folder / "case.toml") << toml;
    int line = 1;
    for (std::size_t k = 0; k < toml.find("fill = \"box"); ++k) line += toml[k] == '\n';
    std::string out;
    EXPECT_EQ(cgdem::test::runCgdem("check " + (folder / "case.toml").string(), out), 1) << out;
    EXPECT_THAT(out, HasSubstr((folder / "case.toml").string() + ":" + std::to_string(line) + ":"));
    EXPECT_THAT(out, HasSubstr("placed only"));
    EXPECT_THAT(out, HasSubstr("the box reaches beyond the mesh"));
    EXPECT_THAT(out, ::testing::ContainsRegex("about (6[0-9]|7[0-9]) % of the region"));   // π/4 of the square, less the wall band
    out.clear();
    EXPECT_EQ(cgdem::test::runCgdem("check " + kCylinder.string() + " --set \"particles.fill=below 0.04\"", out), 1) << out;
    EXPECT_THAT(out, HasSubstr("the mesh below z = 0.04 m"));
    EXPECT_THAT(out, ::testing::Not(HasSubstr("box")));
}

// The cell Courant warning: the duct's laminar flow at 8 times its step (inlet number 2, accepted by
// force_dt; the developing profile runs its core cells at about twice that) warns naming gas.dt; the duct as
// shipped does not.
TEST(PlausibilityChecks, CellCourantAboveItsLimitWarnsAndTheShippedStepDoesNot) {
    const fs::path duct = fs::path(CGDEM_SOURCE_DIR) / "cases" / "duct", folder = cgdem::test::testFolder();
    std::string out;
    ASSERT_EQ(cgdem::test::runCgdem("run " + duct.string() + " --end 0.4 --quiet --set gas.dt=0.04 --set gas.force_dt=true --out " +
                                        (folder / "coarse").string(), out), 0) << out;
    const nlohmann::json coarse = readJson(folder / "coarse" / "summary.json");
    EXPECT_GT(coarse.at("gas").at("max_courant").get<double>(), 2.5);
    ASSERT_EQ(coarse.at("warnings").size(), 1u) << coarse.at("warnings");
    EXPECT_THAT(coarse.at("warnings")[0].get<std::string>(), HasSubstr("gas.dt = 0.04 s: the cell Courant number reached"));
    EXPECT_THAT(coarse.at("results").at("warnings")[0].get<std::string>(), HasSubstr("check it with gas.dt = "));
    out.clear();
    ASSERT_EQ(cgdem::test::runCgdem("run " + duct.string() + " --end 0.1 --quiet --out " + (folder / "shipped").string(), out), 0) << out;
    const nlohmann::json shipped = readJson(folder / "shipped" / "summary.json");
    EXPECT_LT(shipped.at("gas").at("max_courant").get<double>(), 2.5);
    EXPECT_TRUE(shipped.at("warnings").empty()) << shipped.at("warnings");
}

// The clamped-voidage warning: a floor above the packed bed's voidage (0.6 against about 0.45) clamps the
// settling bed's cells and says so naming the key; the demo's own floor (0.35) clamps nothing.
TEST(PlausibilityChecks, ClampedVoidageWarnsNamingTheFloorAndTheDemoDoesNot) {
    const fs::path folder = cgdem::test::testFolder();
    std::string out;
    ASSERT_EQ(cgdem::test::runCgdem("run " + kDemo.string() + " --end 0.15 --quiet --threads 2 --set coupling.min_voidage=0.6 --out " +
                                        (folder / "floor").string(), out, 300), 0) << out;
    const nlohmann::json floor = readJson(folder / "floor" / "summary.json");
    EXPECT_GT(floor.at("health").at("clamped_voidage_cells").get<long>(), 0);
    bool named = false;
    for (const auto& w : floor.at("warnings")) named |= w.get<std::string>().find("coupling.min_voidage = 0.6: the parcels' voidage fell below") != std::string::npos;
    EXPECT_TRUE(named) << floor.at("warnings");
    out.clear();
    ASSERT_EQ(cgdem::test::runCgdem("run " + kDemo.string() + " --end 0.15 --quiet --threads 2 --out " + (folder / "shipped").string(), out, 300),
              0) << out;
    const nlohmann::json shipped = readJson(folder / "shipped" / "summary.json");
    EXPECT_EQ(shipped.at("health").at("clamped_voidage_cells").get<long>(), 0);
    for (const auto& w : shipped.at("warnings")) EXPECT_THAT(w.get<std::string>(), ::testing::Not(HasSubstr("min_voidage"))) << w;
}
