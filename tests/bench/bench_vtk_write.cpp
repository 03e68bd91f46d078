// Size and write time of the VTK snapshot in each output.vtk_encoding, on a case's real fields: runs the
// case with the engine to --end (so the parcels move and the gas is not at rest), then writes its gas .vtu
// and parcel .vtp alternately inline and appended, --repeat times each, and prints the median write time
// and the file sizes of each encoding and their ratio.
//   build/bench/bench_vtk_write cases/demo --end 0.5
//   build/bench/bench_vtk_write cases/psri_semicircular --end 0.0002 --threads 2
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <tbb/global_control.h>

#include "engine/graph/Simulation.hpp"
#include "io/CaseMesh.hpp"
#include "io/Config.hpp"
#include "io/VtkWriter.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: bench_vtk_write CASE [--end T] [--repeat N] [--threads N] [--out DIR]\n");
        return 1;
    }
    double end = 0.0;
    int repeat = 5, threads = 2;
    std::filesystem::path out = std::filesystem::temp_directory_path() / "cgdem_bench_vtk_write";
    for (int i = 2; i + 1 < argc; i += 2) {
        const std::string key = argv[i], value = argv[i + 1];
        if (key == "--end") end = std::stod(value);
        else if (key == "--repeat") repeat = std::stoi(value);
        else if (key == "--threads") threads = std::stoi(value);
        else if (key == "--out") out = value;
        else {
            std::fprintf(stderr, "bench_vtk_write: unknown option %s\n", key.c_str());
            return 1;
        }
    }
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    cgdem::CaseParams params = cgdem::io::loadConfig(argv[1]);
    if (end > 0.0) params.time.end = end;
    const auto mesh = cgdem::io::loadCaseMesh(params);
    cgdem::graph::Simulation simulation(params, mesh);
    const auto& state = simulation.state();
    const long lastStep = std::llround(params.time.end / simulation.stepping().couplingDt);
    if (end > 0.0)
        while (state.step < lastStep) simulation.run(static_cast<double>(state.step + 1) * simulation.stepping().couplingDt);

    const std::size_t parcels = state.parcelPositions ? state.parcelPositions().size() / 3 : 0;
    std::filesystem::create_directories(out);
    struct Result {
        const char* name;
        cgdem::VtkEncoding encoding;
        std::vector<double> gas_ms, parcels_ms;
        std::uintmax_t gasBytes = 0, parcelBytes = 0;
    };
    std::vector<Result> results{{"inline", cgdem::VtkEncoding::Inline, {}, {}},
                                {"appended", cgdem::VtkEncoding::Appended, {}, {}}};
    for (int r = 0; r < repeat; ++r) {
        for (Result& result : results) {   // alternate the encodings: the machine is shared and noisy
            const auto gasFile = out / (std::string("gas_") + result.name + ".vtu");
            const auto parcelFile = out / (std::string("parcels_") + result.name + ".vtp");
            if (!state.cellFields.empty()) {
                const auto t0 = Clock::now();
                cgdem::io::writeStateCellsVtu(gasFile, state, result.encoding);
                result.gas_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
                result.gasBytes = std::filesystem::file_size(gasFile);
            }
            if (state.parcelPositions) {
                const auto t0 = Clock::now();
                cgdem::io::writeStateParcelsVtp(parcelFile, state, result.encoding);
                result.parcels_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
                result.parcelBytes = std::filesystem::file_size(parcelFile);
            }
        }
    }
    std::printf("%s at t = %g s: %lld cells, %zu parcels; median of %d writes each, alternating\n", params.name.c_str(),
                state.time, static_cast<long long>(mesh->nCells()), parcels, repeat);
    std::printf("%-9s %12s %10s %14s %10s\n", "encoding", "gas bytes", "gas ms", "parcel bytes", "parcel ms");
    for (const Result& r : results)
        std::printf("%-9s %12ju %10.1f %14ju %10.1f\n", r.name, r.gasBytes, median(r.gas_ms), r.parcelBytes,
                    median(r.parcels_ms));
    const Result &in = results[0], &ap = results[1];
    std::printf("inline / appended: gas size %.3f time %.3f, parcels size %.3f time %.3f\n",
                ap.gasBytes ? double(in.gasBytes) / double(ap.gasBytes) : 0.0,
                median(ap.gas_ms) > 0 ? median(in.gas_ms) / median(ap.gas_ms) : 0.0,
                ap.parcelBytes ? double(in.parcelBytes) / double(ap.parcelBytes) : 0.0,
                median(ap.parcels_ms) > 0 ? median(in.parcels_ms) / median(ap.parcels_ms) : 0.0);
    return 0;
}
