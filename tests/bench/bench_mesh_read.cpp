// Timed run (not Google Benchmark: one cold read per process is the quantity): read a ~1 M-cell
// tetrahedral .msh through the gmsh API (in the reader's child process), build the finite-volume
// addressing and geometry, and print seconds per phase and peak memory (the solver's, and gmsh's child). Run once per thread count, each in its own process, so the peak
// resident size belongs to that run:
//   build/bench/bench_mesh_read --threads 1   and   --threads 2
// The .msh is generated once from cases/rect_bed/rect_bed.geo (tetrahedra, --size, default 4.1 mm ≈ 1 M
// cells) with the gmsh API into --cache (default build/bench/cache) and reused.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gmsh.h>
#include <tbb/global_control.h>

#include "mesh/GmshReader.hpp"
#include "mesh/MeshBuilder.hpp"
#include "mesh/MeshQuality.hpp"
#include "mesh/MshPrecheck.hpp"

namespace {
double peakMegabytes(int who = RUSAGE_SELF) {
    rusage usage{};
    getrusage(who, &usage);
    return usage.ru_maxrss / 1024.0;
}
double secondsSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
} // namespace

int main(int argc, char** argv) {
    int threads = 2;
    double size = 0.0041;
    std::filesystem::path cache = std::filesystem::path(CGDEM_SOURCE_DIR) / "build" / "bench" / "cache";
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string key = argv[i];
        if (key == "--threads") threads = std::atoi(argv[i + 1]);
        else if (key == "--size") size = std::atof(argv[i + 1]);
        else if (key == "--cache") cache = argv[i + 1];
        else { std::fprintf(stderr, "unknown option %s\n", key.c_str()); return 1; }
    }
    std::filesystem::create_directories(cache);
    const auto msh = cache / ("rect_bed_tet_" + std::to_string(static_cast<int>(size * 1e5)) + ".msh");
    if (!std::filesystem::exists(msh)) {
        std::printf("generating %s (once) ...\n", msh.string().c_str());
        // Meshed with the gmsh API (the reader's own ONELAB parameters) and written as binary .msh 4.1.
        gmsh::initialize();
        gmsh::option::setNumber("General.Terminal", 0);
        gmsh::onelab::setNumber("Parameters/size", {size});
        gmsh::onelab::setNumber("Parameters/hexahedra", {0.0});
        gmsh::open((std::filesystem::path(CGDEM_SOURCE_DIR) / "cases/rect_bed/rect_bed.geo").string());
        gmsh::model::mesh::generate(3);
        gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
        gmsh::option::setNumber("Mesh.Binary", 1);
        gmsh::write(msh.string());
        gmsh::finalize();
    }
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const double baseline = peakMegabytes();
    auto t0 = std::chrono::steady_clock::now();
    cgdem::mesh::precheckMsh(msh);
    const double precheckSeconds = secondsSince(t0);
    t0 = std::chrono::steady_clock::now();
    const cgdem::mesh::RawMesh raw = cgdem::mesh::readGmsh(msh);   // the pre-check again, then gmsh in a child
    const double readSeconds = secondsSince(t0);
    t0 = std::chrono::steady_clock::now();
    const cgdem::mesh::Mesh mesh = cgdem::mesh::buildMesh(raw);
    const double buildSeconds = secondsSince(t0);
    t0 = std::chrono::steady_clock::now();
    const cgdem::mesh::MeshQuality quality = cgdem::mesh::computeQuality(mesh);
    const double qualitySeconds = secondsSince(t0);
    std::printf("threads %d: %d cells, %d faces\n", threads, mesh.nCells(), mesh.nFaces());
    std::printf("  read (pre-check + gmsh API in a child process) %.2f s, of which pre-check %.2f s; addressing + "
                "geometry %.2f s, quality %.2f s, total %.2f s\n", readSeconds, precheckSeconds,
                buildSeconds, qualitySeconds, readSeconds + buildSeconds + qualitySeconds);
    std::printf("  gmsh child process peak resident %.0f MB\n", peakMegabytes(RUSAGE_CHILDREN));
    std::printf("  Mesh arrays %.0f B per cell; peak resident %.0f MB (%.0f B per cell above the %.0f MB baseline)\n",
                double(mesh.memoryBytes()) / mesh.nCells(), peakMegabytes(),
                (peakMegabytes() - baseline) * 1048576.0 / mesh.nCells(), baseline);
    std::printf("  max non-orthogonality %.1f deg\n", quality.maxNonOrthogonality);
    return 0;
}
