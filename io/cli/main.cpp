// The cgdem command line: run, check, graph, mesh, study. Exit code 0 on
// success, 1 on bad input (one line naming file:line / key / entity first), 2 on a run that became
// unstable, 128 + the signal (130 SIGINT, 143 SIGTERM) for a run stopped cleanly by a signal after writing
// its checkpoint; every exception ends here as one of these, never as a crash.
#include <CLI/CLI.hpp>

#include <cmath>

#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include "engine/coupling/FluidizationVelocities.hpp"
#include "engine/gas/CourantNumber.hpp"
#include "engine/graph/Simulation.hpp"
#include "io/AtomicFile.hpp"
#include "io/CaseMesh.hpp"
#include "io/CaseRun.hpp"
#include "io/Config.hpp"
#include "io/FieldReport.hpp"
#include "io/Probes.hpp"
#include "io/RunReport.hpp"
#include "io/RunResults.hpp"
#include "io/MeshReport.hpp"
#include "io/Study.hpp"
#include "mesh/InputError.hpp"

using namespace cgdem;

namespace {

void printCheck(const CaseParams& params, const graph::Simulation& simulation) {
    const auto& mesh = *simulation.state().mesh;
    const auto& stepping = simulation.stepping();
    std::cout << fmt::format("case {} ({})\n", params.name, params.configFile.string());
    std::cout << fmt::format("mesh {}: {} cells, {} faces ({} internal), volume {:.6g} m3\n", mesh.source, mesh.nCells(),
                             mesh.nFaces(), mesh.nInternalFaces, mesh.totalVolume());
    for (const auto& b : params.boundaries) {
        const int p = mesh.findPatch(b.name);
        std::cout << fmt::format("  boundary {:<12} {:<16} {} faces, {:.6g} m2\n", b.name, nameOf(b.type), mesh.patches[p].size,
                                 mesh.patchArea(p));
    }
    std::cout << fmt::format("time: end {:g} s, coupling step {:.6g} s", params.time.end, stepping.couplingDt);
    if (stepping.demSubsteps > 0)
        std::cout << fmt::format(", DEM step {:.6g} s ({} per coupling step)", stepping.demDt, stepping.demSubsteps);
    std::cout << "\n";
    // What the user would otherwise compute by hand: the bed and the flow it is set against.
    const auto& state = simulation.state();
    const double g = std::sqrt(params.gravity[0] * params.gravity[0] + params.gravity[1] * params.gravity[1] +
                               params.gravity[2] * params.gravity[2]);
    if (params.particles && state.summaryCounts.count("parcels")) {
        double mass = 0.0;
        if (const auto* field = io::findField(state.parcelFields, "mass"); field && field->real)
            for (double m : field->real()) mass += m;
        const double area = io::distributorArea(mesh, params);
        const double represented = state.summaryValues.count("particles_represented") ? state.summaryValues.at("particles_represented")() : 0.0;
        std::cout << fmt::format("bed: {} parcels (l = {:g}) representing {:.6g} primary particles of {:.4g} m, {:.4g} kg; "
                                 "over the distributor's {:.4g} m2 W/A = {:.4g} Pa\n",
                                 state.summaryCounts.at("parcels")(), params.coarseGraining.scaleFactor, represented,
                                 params.particles->diameter, mass, area, area > 0.0 ? mass * g / area : 0.0);
    }
    if (params.particles && params.gas) {
        const coupling::FluidizationInputs in{params.particles->diameter, params.particles->density, params.gas->density,
                                               params.gas->viscosity, g};
        const double umf = coupling::minimumFluidizationVelocityWenYu(in), u = io::superficialInletVelocity(mesh, params);
        std::cout << fmt::format("flow: U {:.4g} m/s = {:.3g} U_mf (U_mf {:.4g} m/s, Wen & Yu; terminal velocity {:.4g} m/s, "
                                 "Schiller & Naumann)\n", u, umf > 0.0 ? u / umf : 0.0, umf, coupling::terminalVelocitySchillerNaumann(in));
    }
    if (state.summaryValues.count("gas.inlet_courant"))
        std::cout << fmt::format("gas step {:.6g} s: inlet Courant number {:.3g} (refused above {:g}; a run warns when a "
                                 "cell's number exceeds {:g})\n",
                                 stepping.couplingDt, state.summaryValues.at("gas.inlet_courant")(), gas::kInletCourantLimit,
                                 gas::kCourantWarning);
    std::cout << "effects (" << simulation.scene().effects.size() << "):\n";
    for (const auto* e : simulation.scene().effects)
        std::cout << fmt::format("  {:<26} {:<12} {}\n", e->name, graph::phaseName(e->phase), e->summary);
    std::cout << fmt::format("graph: {} nodes{}\n", simulation.graph().outer().tasks().size(),
                             simulation.graph().dem() ? fmt::format(" (+{} in the DEM sub-step graph)", simulation.graph().dem()->tasks().size()) : "");
    // What a task takes from another effect if the scene has it: shown either way, so nothing is lost silently.
    auto optional = [](const graph::TaskGraph& g) {
        for (const auto& task : g.tasks()) {
            for (const auto& f : task.satisfiedReads) std::cout << fmt::format("  optional read {} of {}: satisfied\n", f, task.name);
            for (const auto& f : task.absentReads)
                std::cout << fmt::format("  optional read {} of {}: absent (no enabled effect writes it)\n", f, task.name);
        }
    };
    optional(simulation.graph().outer());
    if (simulation.graph().dem()) optional(*simulation.graph().dem());
    std::cout << fmt::format("fields: {} declared, {} B stored (cgdem graph --fields lists them)\n", simulation.state().fields.size(),
                             simulation.state().fields.totalBytes());
}

} // namespace

int main(int argc, char** argv) {
    io::startResidentBytes();   // the baseline of the memory report: before any case is built
    CLI::App app{"cgdem: CFD coupled with coarse-grained DEM for gas-solid fluidized beds"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "cgdem 0.1.0");

    std::string casePath;
    std::vector<std::string> overrides;
    io::RunOptions runOptions;
    double end = 0.0;
    std::string out;

    auto* run = app.add_subcommand("run", "run a case: writes case.pvd, summary.json and the log into the output folder");
    run->add_option("case", casePath, "case folder holding case.toml, or a .toml file")->required();
    run->add_option("--threads", runOptions.threads, "worker threads (default: all)")->check(CLI::NonNegativeNumber);
    run->add_option("--end", end, "simulated end time [s], overrides [time] end")->check(CLI::PositiveNumber);
    run->add_option("--out", out, "output folder (default out/<case name>)");
    run->add_option("--set", overrides, "override a config key: --set section.key=value (repeatable)");
    run->add_flag("--quiet", runOptions.quiet, "no progress line and no profile table");
    run->add_option("--progress-interval", runOptions.progressInterval_s,
                    "wall seconds between plain progress lines when stdout is not a terminal, and in log.txt (default 30; 0: none)")
        ->check(CLI::NonNegativeNumber);
    std::string restart;
    run->add_option("--restart", restart, "continue from a checkpoint (checkpoint_a.bin / checkpoint_b.bin of an earlier run)");

    auto* check = app.add_subcommand("check", "validate config and mesh, print what would run");
    check->add_option("case", casePath, "case folder or .toml")->required();
    check->add_option("--set", overrides, "override a config key");

    bool dot = false;
    auto* graphCmd = app.add_subcommand("graph", "print the task graph of the scene");
    graphCmd->add_option("case", casePath, "case folder or .toml")->required();
    graphCmd->add_option("--set", overrides, "override a config key");
    graphCmd->add_flag("--dot", dot, "Graphviz output");
    bool listFields = false;
    graphCmd->add_flag("--fields", listFields, "list the scene's fields (owner, where, type, bytes, flags) and the other structures' memory");

    io::MeshReportOptions meshOptions;
    auto* meshCmd = app.add_subcommand("mesh", "mesh statistics and quality; writes mesh.vtu (mesh_size_H.vtu with --size H)");
    meshCmd->add_option("case", casePath, "case folder, .toml, .msh or .geo")->required();
    meshCmd->add_option("--size", meshOptions.size, "target cell size for .geo meshing [m]")->check(CLI::PositiveNumber);
    meshCmd->add_flag("--json", meshOptions.json, "print JSON instead of text");
    meshCmd->add_option("--out", out, "folder for the .vtu (default out/<name>)");
    meshCmd->add_option("--set", overrides, "override a config key");

    io::StudyOptions studyOptions;
    std::vector<std::string> varies;
    std::string reference;
    auto* studyCmd = app.add_subcommand("study", "run variants of a case and tabulate their errors against a reference and their cost");
    studyCmd->add_option("case", casePath, "case folder or .toml")->required();
    studyCmd->add_option("--vary", varies, "KEY=V1,V2,...: one axis of the study (repeatable: cartesian product)")->required();
    studyCmd->add_option("--reference", reference, "the reference variant: a value of the single axis or a variant label (default: the first)");
    std::string referenceRun;
    studyCmd->add_option("--reference-run", referenceRun, "a finished run's output folder (its summary.json) as the reference, instead of a variant")
        ->check(CLI::ExistingDirectory);
    studyCmd->add_option("--end", end, "simulated end time of every variant [s]")->check(CLI::PositiveNumber);
    studyCmd->add_option("--out", out, "study folder (default out/study_<case>)");
    studyCmd->add_option("--set", overrides, "override a config key in every variant");
    studyCmd->add_option("--threads", studyOptions.threads, "threads per variant (default: all)")->check(CLI::NonNegativeNumber);
    studyCmd->add_option("--progress-interval", studyOptions.progressInterval_s,
                         "wall seconds between the running variant's progress lines (default 30; 0: none)")
        ->check(CLI::NonNegativeNumber);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 1;
    }

    try {
        if (*run) {
            if (end > 0.0) runOptions.endTime = end;
            runOptions.outDir = out;
            const CaseParams params = io::loadConfig(casePath, overrides);
            runOptions.restartFrom = restart;
            const io::RunResult result = io::runCase(params, runOptions);
            if (result.stopSignal != 0) {
                // The command that continues the run: this one's case, overrides, end and output folder.
                std::string resume = fmt::format("{} run {}", argv[0], casePath);
                for (const auto& o : overrides) resume += fmt::format(" --set {}", o);
                if (end > 0.0) resume += fmt::format(" --end {}", end);
                resume += fmt::format(" --out {} --restart {}", result.outDir.string(), result.lastCheckpoint.string());
                std::cerr << fmt::format("stopped by signal {} at step {}; checkpoint {}\ncontinue with: {}\n",
                                         result.stopSignal, result.steps, result.lastCheckpoint.string(), resume);
                return 128 + result.stopSignal;
            }
            if (!runOptions.quiet) std::cout << "output in " << result.outDir.string() << "\n";
        } else if (*check || *graphCmd) {
            const CaseParams params = io::loadConfig(casePath, overrides);
            graph::Simulation simulation(params, io::loadCaseMesh(params));
            if (*check) printCheck(params, simulation);
            else if (listFields) std::cout << io::describeFields(simulation.state());
            else std::cout << (dot ? simulation.graph().dot() : simulation.graph().describe());
        } else if (*studyCmd) {
            io::loadConfig(casePath, overrides);   // refuse a bad case once, not once per variant
            studyOptions.casePath = casePath;
            for (const auto& v : varies) studyOptions.axes.push_back(io::parseVary(v));
            studyOptions.overrides = overrides;
            if (!reference.empty()) studyOptions.reference = reference;
            if (!referenceRun.empty()) studyOptions.referenceRun = referenceRun;
            if (end > 0.0) studyOptions.endTime = end;
            studyOptions.outDir = out;
            const io::StudyResult result = io::runStudy(studyOptions);
            std::cout << fmt::format("study in {}: study.csv, study.md{}\n", result.outDir.string(),
                                     result.plotWritten ? ", study.png" : fmt::format(" (no plot: {})", result.plotMessage));
            if (result.failedVariants > 0) std::cout << result.failedVariants << " variant(s) failed\n";
        } else if (*meshCmd) {
            meshOptions.outDir = out;
            meshOptions.overrides = overrides;
            io::reportMesh(casePath, meshOptions, std::cout);
        }
    } catch (const InputError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    } catch (const InstabilityError& e) {
        std::cerr << "unstable: " << e.what() << "\n";
        return 2;
    } catch (const io::OutputError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    } catch (const std::invalid_argument& e) {
        // Graph construction and scene errors (a field without producer, nothing to simulate).
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "internal error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
