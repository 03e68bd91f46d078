// `cgdem run` end to end on a tiny pure-DEM scene: the output folder holds what the README promises, the
// VTK files read back with the counts summary.json reports, the resolved config reloads to the same
// parameters, and the real scene holds only the effects it calls for.
#include "CgdemProcess.hpp"
#include "TestFolder.hpp"
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <thread>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>

#include "engine/graph/Simulation.hpp"
#include "io/CaseMesh.hpp"
#include "io/Config.hpp"

extern char** environ;

using namespace cgdem;
using ::testing::HasSubstr;

namespace {


std::filesystem::path writeTinyCase() {
    const auto dir = cgdem::test::testFolder() / "tiny";
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "case.toml") << R"([case]
name = "tiny"
[mesh]
file = ")" << (std::filesystem::path(CGDEM_SOURCE_DIR) / "cases/demo/demo.geo").string() << R"("
size = 0.01
[boundary.inlet]
type = "wall"
[boundary.outlet]
type = "pressure_outlet"
[boundary.walls]
type = "wall"
[particles]
density = 2523.0
diameter = 3e-3
count = 200
count_of = "parcels"
fill = "box [0, 0, 0.05] [0.05, 0.05, 0.2]"
restitution = 0.9
[time]
end = 0.02
[output]
vtk_interval = 0.01
)";
    return dir;
}

int run(const std::string& arguments, std::string* output = nullptr) {
    const std::string command = "timeout 300 " + std::string(CGDEM_BINARY) + " " + arguments + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    std::array<char, 4096> buffer{};
    std::string text;
    while (std::fgets(buffer.data(), buffer.size(), pipe)) text += buffer.data();
    const int status = pclose(pipe);
    if (output) *output = text;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace

TEST(RunCase, WritesSeriesSummaryAndResolvedConfig) {
    const auto dir = writeTinyCase();
    const auto out = dir / "out";
    std::filesystem::remove_all(out);
    std::string log;
    ASSERT_EQ(run("run " + dir.string() + " --out " + out.string() + " --threads 2", &log), 0) << log;
    EXPECT_THAT(log, HasSubstr("dem.pair_contacts"));   // the profile table
    for (const char* file : {"case.pvd", "summary.json", "case.resolved.toml", "log.txt", "parcels_000000.vtp", "parcels_000002.vtp"})
        EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
    EXPECT_FALSE(std::filesystem::exists(out / "gas_000000.vtu")) << "a pure DEM run writes no gas cells";

    nlohmann::json summary;
    std::ifstream(out / "summary.json") >> summary;
    EXPECT_EQ(summary["case"], "tiny");
    EXPECT_EQ(summary["threads"], 2);
    EXPECT_EQ(summary["parcels"], 200);
    EXPECT_EQ(summary["conservation"]["parcels_lost"], 0);
    EXPECT_EQ(summary["conservation"]["parcels_inserted"].get<long>() - summary["conservation"]["parcels_exited"].get<long>() -
                  summary["conservation"]["parcels_lost"].get<long>(),
              summary["parcels"].get<long>());
    EXPECT_DOUBLE_EQ(summary["time"]["end_s"].get<double>(), 0.02);
    EXPECT_EQ(summary["time"]["steps_gas"], 0);
    EXPECT_GT(summary["time"]["steps_dem"].get<long>(), 0);
    EXPECT_NEAR(summary["time"]["steps_dem"].get<double>() * summary["time"]["dt_dem_s"].get<double>(), 0.02, 1e-12);
    EXPECT_NEAR(summary["mesh"]["volume_m3"].get<double>(), 0.05 * 0.05 * 0.2, 1e-15);
    ASSERT_TRUE(summary["task_time_s"].contains("dem.pair_contacts"));
    double inner = 0.0;
    for (auto& [name, seconds] : summary["task_time_s"].items())
        if (name != "dem.substeps" && name != "dem.locate") inner += seconds.get<double>();
    EXPECT_LE(inner, summary["task_time_s"]["dem.substeps"].get<double>() * 1.001) << "inner nodes run inside the composite";
    EXPECT_LE(summary["task_time_s"]["dem.substeps"].get<double>(), summary["wall_time_s"].get<double>());

    // The series lists the three parcel snapshots with their times, and the last one has every parcel.
    auto parser = vtkSmartPointer<vtkXMLDataParser>::New();
    parser->SetFileName((out / "case.pvd").string().c_str());
    ASSERT_EQ(parser->Parse(), 1);
    vtkXMLDataElement* collection = parser->GetRootElement()->FindNestedElementWithName("Collection");
    ASSERT_NE(collection, nullptr);
    ASSERT_EQ(collection->GetNumberOfNestedElements(), 3);
    const double times[] = {0.0, 0.01, 0.02};
    for (int i = 0; i < 3; ++i) {
        vtkXMLDataElement* dataset = collection->GetNestedElement(i);
        EXPECT_NEAR(std::stod(dataset->GetAttribute("timestep")), times[i], 1e-12);
        EXPECT_EQ(std::string(dataset->GetAttribute("file")), "parcels_00000" + std::to_string(i) + ".vtp");
    }
    auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    reader->SetFileName((out / "parcels_000002.vtp").string().c_str());
    reader->Update();
    vtkPolyData* parcels = reader->GetOutput();
    EXPECT_EQ(parcels->GetNumberOfPoints(), 200);
    for (const char* array : {"diameter", "primary_diameter", "scale_factor", "velocity", "angular_velocity", "force", "id", "mass"})
        EXPECT_NE(parcels->GetPointData()->GetArray(array), nullptr) << array;

    // The resolved config is a complete config: it loads to the same parameters.
    const CaseParams original = io::loadConfig(dir);
    std::filesystem::copy_file(out / "case.resolved.toml", dir / "resolved.toml", std::filesystem::copy_options::overwrite_existing);
    CaseParams reloaded = io::loadConfig(dir / "resolved.toml");
    reloaded.configFile = original.configFile;
    for (std::size_t b = 0; b < reloaded.boundaries.size(); ++b) reloaded.boundaries[b].line = original.boundaries[b].line;
    if (reloaded.particles) reloaded.particles->fillWhere = original.particles->fillWhere;   // where each file has the key
    EXPECT_TRUE(reloaded == original);
}

TEST(RunCase, ResultsDoNotDependOnTheThreadCount) {
    const auto dir = writeTinyCase();
    for (int threads : {1, 2}) {
        const auto out = dir / ("threads" + std::to_string(threads));
        ASSERT_EQ(run("run " + dir.string() + " --quiet --end 0.01 --threads " + std::to_string(threads) + " --out " + out.string()), 0);
    }
    auto read = [](const std::filesystem::path& file) {
        std::ifstream in(file, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    EXPECT_EQ(read(dir / "threads1" / "parcels_000001.vtp"), read(dir / "threads2" / "parcels_000001.vtp"));
}

TEST(RunCase, ProbeKineticEnergyCountsRotationAndContactForcesCarryTheSettledBed) {
    // The tiny pour, left to settle: (1) the probes' kinetic energy is the DEM's translational plus
    // rotational total, 1/2 m v^2 + 1/2 (2/5 m r^2) w^2 from the written arrays; (2) pair forces cancel
    // in the sum, so the contact forces of the resting bed add up to minus its weight (the walls carry it).
    const auto dir = writeTinyCase();
    const auto out = dir / "settled";
    std::filesystem::remove_all(out);
    std::string log;
    ASSERT_EQ(run("run " + dir.string() + " --quiet --end 0.6 --set particles.restitution=0.3 --set particles.youngs_modulus=1e7"
                  " --set output.vtk_interval=0.1"
                  " --set output.probe_interval=0.1 --out " + out.string(), &log), 0) << log;
    std::ifstream csv(out / "probes.csv");
    std::string line;
    std::getline(csv, line);
    ASSERT_THAT(line, HasSubstr("kinetic_energy_j"));
    std::vector<std::string> header;
    for (std::stringstream cells(line); std::getline(cells, line, ',');) header.push_back(line);
    const auto column = static_cast<std::size_t>(std::find(header.begin(), header.end(), "kinetic_energy_j") - header.begin());
    std::vector<double> probeEnergy;
    while (std::getline(csv, line)) {
        std::vector<double> row;
        for (std::stringstream cells(line); std::getline(cells, line, ',');) row.push_back(std::stod(line));
        probeEnergy.push_back(row.at(column));
    }
    ASSERT_EQ(probeEnergy.size(), 7u);   // t = 0, 0.1, ..., 0.6

    double rotationalSeen = 0.0, weight = 0.0, contactZ = 0.0;
    for (int frame = 1; frame <= 6; ++frame) {
        auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
        reader->SetFileName((out / fmt::format("parcels_{:06d}.vtp", frame)).c_str());
        reader->Update();
        vtkPointData* data = reader->GetOutput()->GetPointData();
        vtkDataArray *v = data->GetArray("velocity"), *w = data->GetArray("angular_velocity"), *m = data->GetArray("mass"),
                     *d = data->GetArray("diameter"), *f = data->GetArray("contact_force");
        ASSERT_TRUE(v && w && m && d && f);
        double translational = 0.0, rotational = 0.0;
        weight = contactZ = 0.0;
        for (vtkIdType i = 0; i < v->GetNumberOfTuples(); ++i) {
            const double mass = m->GetTuple1(i), radius = d->GetTuple1(i) / 2;
            for (int c = 0; c < 3; ++c) {
                translational += 0.5 * mass * std::pow(v->GetComponent(i, c), 2);
                rotational += 0.5 * 0.4 * mass * radius * radius * std::pow(w->GetComponent(i, c), 2);
            }
            weight += mass * 9.81;
            contactZ += f->GetComponent(i, 2);
        }
        EXPECT_NEAR(probeEnergy[frame], translational + rotational, 1e-9 * probeEnergy[frame] + 1e-300) << "t = " << 0.1 * frame;
        rotationalSeen = std::max(rotationalSeen, rotational / (translational + rotational));
    }
    EXPECT_GT(rotationalSeen, 1e-3) << "the pour should spin parcels up";
    EXPECT_LT(probeEnergy.back(), 1e-3 * weight * 0.05) << "not settled: kinetic energy above 0.1 % of the bed's weight times 5 cm";
    EXPECT_NEAR(contactZ, weight, 0.02 * weight);
}

TEST(RunCase, SigintStopsTheRealBinaryWithALoadableCheckpoint) {
    // What a user's Ctrl-C does to `cgdem run`: a clean stop (exit 130), the summary says so, and the
    // checkpoint it wrote continues the run.
    const auto dir = writeTinyCase();
    const auto out = dir / "interrupted";
    std::filesystem::remove_all(out);
    const std::vector<std::string> args{CGDEM_BINARY, "run", dir.string(), "--quiet", "--end", "100",
                                        "--set", "output.probe_interval=0.001", "--out", out.string()};
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t child = 0;
    ASSERT_EQ(posix_spawn(&child, CGDEM_BINARY, nullptr, nullptr, argv.data(), environ), 0);
    auto probeRows = [&] {
        std::ifstream in(out / "probes.csv");
        std::string line, last;
        int rows = 0;
        while (std::getline(in, line)) ++rows, last = line;
        return std::make_pair(rows, last);
    };
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (probeRows().first < 5 && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ASSERT_GE(probeRows().first, 5) << "the run wrote no probes within 120 s";
    ASSERT_EQ(kill(child, SIGINT), 0);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 130);
    nlohmann::json summary;
    std::ifstream(out / "summary.json") >> summary;
    EXPECT_EQ(summary["interrupted"]["signal"], SIGINT);
    ASSERT_TRUE(std::filesystem::exists(out / "checkpoint_a.bin"));

    const std::string lastRow = probeRows().second;
    const double stoppedNear = std::stod(lastRow.substr(0, lastRow.find(',')));
    std::string log;
    EXPECT_EQ(run("run " + dir.string() + " --quiet --restart " + (out / "checkpoint_a.bin").string() +
                  fmt::format(" --end {}", stoppedNear + 0.005) + " --out " + (dir / "continued").string(), &log), 0) << log;
    nlohmann::json continued;
    std::ifstream(dir / "continued" / "summary.json") >> continued;
    EXPECT_GT(continued["restart"]["from_step"].get<long>(), 0);
    EXPECT_EQ(continued["conservation"]["parcels_lost"], 0);
}

// A batch job (stdout into a file, as under nohup or a cluster queue) sees plain progress lines while the
// run goes, at --progress-interval, and log.txt has the same lines; Ctrl-C then says how to continue.
TEST(RunCase, BatchStdoutShowsProgressLinesWhileTheRunGoes) {
    const auto dir = writeTinyCase();
    const auto out = dir / "batch";
    std::filesystem::remove_all(out);
    const auto stdoutFile = dir / "stdout.txt", stderrFile = dir / "stderr.txt";
    const double interval_s = 0.2;
    const std::vector<std::string> args{CGDEM_BINARY, "run", dir.string(), "--end", "100", "--progress-interval",
                                        fmt::format("{}", interval_s), "--out", out.string()};
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 1, stdoutFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&files, 2, stderrFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t child = 0;
    ASSERT_EQ(posix_spawn(&child, CGDEM_BINARY, &files, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&files);
    auto progressLines = [](const std::filesystem::path& file, const std::string& prefix) {
        std::ifstream in(file);
        std::string line;
        int lines = 0;
        while (std::getline(in, line)) {
            if (line.find('\r') != std::string::npos) return -1;   // a redrawn line does not belong in a file
            if (line.find(prefix) != std::string::npos && line.find(" / 100 s") != std::string::npos) ++lines;
        }
        return lines;
    };
    const auto start = std::chrono::steady_clock::now(), deadline = start + std::chrono::seconds(120);
    std::chrono::steady_clock::time_point firstSeen{};
    bool running = true;
    while (progressLines(stdoutFile, "t ") < 4 && std::chrono::steady_clock::now() < deadline) {
        if (progressLines(stdoutFile, "t ") >= 1 && firstSeen == std::chrono::steady_clock::time_point{})
            firstSeen = std::chrono::steady_clock::now();
        int status = 0;
        if (waitpid(child, &status, WNOHANG) == child) {
            running = false;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const auto fourSeen = std::chrono::steady_clock::now();
    ASSERT_TRUE(running) << "the run ended before it printed progress: " << cgdem::test::readWholeFile(stderrFile);
    const int lines = progressLines(stdoutFile, "t ");
    EXPECT_GE(lines, 4) << "stdout of the running job: " << cgdem::test::readWholeFile(stdoutFile);
    EXPECT_GE(progressLines(out / "log.txt", "progress t "), 2) << "log.txt of the running job";
    // Lines 2, 3 and 4 each came at least one interval after the one before (no flooding).
    EXPECT_GE(std::chrono::duration<double>(fourSeen - firstSeen).count(), 3 * interval_s - 0.05);
    ASSERT_EQ(kill(child, SIGINT), 0);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    const std::string err = cgdem::test::readWholeFile(stderrFile);
    EXPECT_THAT(err, HasSubstr("continue with: " + std::string(CGDEM_BINARY) + " run " + dir.string() + " --end 100 --out " +
                               out.string() + " --restart " + (out / "checkpoint_a.bin").string()));
}

TEST(RunCase, RealPureDemSceneHasNoGasOrCouplingNodes) {
    const CaseParams params = io::loadConfig(writeTinyCase());
    graph::Simulation simulation(params, io::loadCaseMesh(params));
    for (const auto& task : simulation.graph().profile()) {
        EXPECT_THAT(task.name, ::testing::Not(::testing::StartsWith("gas.")));
        EXPECT_THAT(task.name, ::testing::Not(::testing::StartsWith("coupling.")));
    }
    ASSERT_NE(simulation.graph().dem(), nullptr);
    // Rotation on, rolling friction 0: a rolling node would be a node the scene did not ask for.
    for (const auto& task : simulation.graph().dem()->tasks()) EXPECT_NE(task.name, "dem.rolling");
}

TEST(RunCase, UnwritableOutputFolderFailsLoudly) {
    const auto dir = writeTinyCase();
    std::ofstream(dir / "a_file") << "x";
    std::string log;
    EXPECT_EQ(run("run " + dir.string() + " --quiet --out " + (dir / "a_file" / "out").string(), &log), 1);
    EXPECT_THAT(log, HasSubstr("a_file/out"));
}

TEST(RunCase, RealPureGasSceneHasNoDemNodes) {
    const CaseParams params = io::loadConfig(std::filesystem::path(CGDEM_SOURCE_DIR) / "cases/duct");
    graph::Simulation simulation(params, io::loadCaseMesh(params));
    EXPECT_EQ(simulation.graph().dem(), nullptr);
    bool hasGas = false;
    for (const auto& task : simulation.graph().profile()) {
        EXPECT_THAT(task.name, ::testing::Not(::testing::StartsWith("dem")));
        EXPECT_THAT(task.name, ::testing::Not(::testing::StartsWith("coupling.")));
        hasGas |= task.name.rfind("gas.", 0) == 0;
    }
    EXPECT_TRUE(hasGas);
    // No parcel arrays either: nothing publishes parcel fields.
    EXPECT_FALSE(static_cast<bool>(simulation.state().parcelPositions));
    EXPECT_TRUE(simulation.state().parcelFields.empty());
}

TEST(RunCase, StudyOfThreeRealVariantsWritesTableAndPlot) {
    const auto dir = writeTinyCase();
    const auto out = dir / "study";
    std::filesystem::remove_all(out);
    std::string log;
    ASSERT_EQ(run("study " + dir.string() + " --vary coarse_graining.scale_factor=1,1.5,2 --end 0.01 --out " + out.string(), &log), 0) << log;
    std::ifstream csv(out / "study.csv");
    std::string header, line;
    std::getline(csv, header);
    EXPECT_THAT(header, HasSubstr("wall_time_s"));
    EXPECT_THAT(header, HasSubstr("speed_up"));
    int rows = 0;
    while (std::getline(csv, line)) {
        if (line.empty()) continue;
        ++rows;
        EXPECT_THAT(line, HasSubstr("ok"));
    }
    EXPECT_EQ(rows, 3);
    EXPECT_TRUE(std::filesystem::exists(out / "study.md"));
    EXPECT_GT(std::filesystem::file_size(out / "study.png"), 1000u);
    // Each variant is a complete run of its own.
    for (const char* variant : {"scale_factor-1", "scale_factor-1.5", "scale_factor-2"})
        EXPECT_TRUE(std::filesystem::exists(out / variant / "summary.json")) << variant;
}

// `cgdem study` shows the running variant's progress, as `cgdem run` does into a file.
TEST(RunCase, StudyPrintsTheRunningVariantsProgress) {
    const auto dir = writeTinyCase();
    const auto out = dir / "study_progress";
    std::filesystem::remove_all(out);
    std::string log;
    ASSERT_EQ(run("study " + dir.string() + " --vary particles.restitution=0.9 --progress-interval 0.1 --out " + out.string(), &log),
              0) << log;
    // At least the line it ended with, whatever the machine's speed; more while it runs.
    EXPECT_THAT(log, HasSubstr("restitution=0.9: t 0.02 / 0.02 s (100.0%)")) << log;
    EXPECT_THAT(cgdem::test::readWholeFile(out / "restitution-0.9" / "stdout.txt"), HasSubstr("t 0.02 / 0.02 s (100.0%)"));
}

TEST(RunCase, CoupledRunWithEmmsWritesTheCorrectionTable) {
    const auto dir = writeTinyCase();
    const auto out = dir / "emms";
    std::string log;
    ASSERT_EQ(run("run " + dir.string() + " --quiet --end 0.004 --set gas.dt=1e-3 --set coupling.drag_correction=zhang2010 --out " +
                      out.string(), &log), 0) << log;
    std::ifstream csv(out / "emms_table.csv");
    ASSERT_TRUE(csv) << "the H_d actually used belongs in the output folder";
    std::string header, line;
    std::getline(csv, header);
    EXPECT_THAT(header, ::testing::StartsWith("voidage,"));
    int rows = 0, corrected = 0;
    while (std::getline(csv, line)) {
        std::stringstream fields(line);
        std::string cell;
        std::getline(fields, cell, ',');
        while (std::getline(fields, cell, ',')) {
            const double hd = std::stod(cell);
            EXPECT_GT(hd, 0.0);
            EXPECT_LE(hd, 1.0);
            corrected += hd < 1.0;
        }
        ++rows;
    }
    EXPECT_GT(rows, 10);
    EXPECT_GT(corrected, 0) << "zhang2010 reduces the drag somewhere in its voidage bands";
    nlohmann::json summary;
    std::ifstream(out / "summary.json") >> summary;
    for (const char* effect : {"coupling.emms", "coupling.drag", "coupling.voidage", "gas.piso", "dem"})
        EXPECT_NE(std::find(summary["effects"].begin(), summary["effects"].end(), effect), summary["effects"].end()) << effect;
}

TEST(RunCase, PiScalingRunsWithTheScaledGasViscosityAndParcelDensity) {
    // Π scaling at l = 2 (Jurtz Eqs. 1–2): the gas solver and the drag see 2 μ, the parcels carry
    // ρ_g + (ρ_p − ρ_g)/2, and each parcel still stands for 8 primaries.
    const auto dir = writeTinyCase();
    const auto out = dir / "pi";
    std::string log;
    ASSERT_EQ(run("run " + dir.string() + " --quiet --end 0.004 --set gas.dt=1e-3 --set gas.density=1.2 --set gas.viscosity=1.8e-5"
                  " --set coarse_graining.scale_factor=2 --set coarse_graining.property_scaling=pi --out " + out.string(),
                  &log), 0) << log;
    nlohmann::json summary;
    std::ifstream(out / "summary.json") >> summary;
    EXPECT_DOUBLE_EQ(summary["gas"]["viscosity_pa_s"].get<double>(), 2 * 1.8e-5);
    EXPECT_DOUBLE_EQ(summary["particles"]["parcel_density_kg_m3"].get<double>(), 1.2 + (2523.0 - 1.2) / 2);
    EXPECT_DOUBLE_EQ(summary["particles_represented"].get<double>(), 200 * 8.0);
    EXPECT_EQ(summary["conservation"]["parcels_lost"].get<long>(), 0);
}
