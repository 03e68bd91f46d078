// libFuzzer target: the checkpoint reader (io/Checkpoint) with the sections of a real pure-DEM scene (one
// tetrahedron, 40 parcels: the state `cgdem run --restart` restores into). Each input is read twice: as it
// is, which mostly exercises the framing and the checksums, and with its section and file checksums
// recomputed wherever the framing parses, so that mutated contents reach the sections' own loaders.
#include <cstring>
#include <memory>

#include "FuzzSupport.hpp"
#include "engine/graph/Simulation.hpp"
#include "io/CaseMesh.hpp"
#include "io/Checkpoint.hpp"
#include "io/Config.hpp"
#include "io/Crc32.hpp"
#include "io/Probes.hpp"
#include "io/RunStatistics.hpp"
#include "engine/graph/CheckpointStream.hpp"
#include "mesh/InputError.hpp"

namespace {

using namespace cgdem;

const char* kMesh = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n2 1 \"walls\"\n$EndPhysicalNames\n"
                    "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n$Elements\n5\n1 2 2 1 1 1 3 2\n"
                    "2 2 2 1 1 1 2 4\n3 2 2 1 1 1 4 3\n4 2 2 1 1 2 3 4\n5 4 2 2 1 1 2 3 4\n$EndElements\n";
const char* kCase = "[mesh]\nfile = \"mesh.msh\"\n[boundary.walls]\ntype = \"wall\"\n[particles]\ndensity = 2500\n"
                    "diameter = 0.02\ncount = 40\ncount_of = \"parcels\"\nfill = \"box [0.05,0.05,0.05] [0.3,0.3,0.3]\"\n"
                    "[time]\nend = 0.004\n[output]\nvtk_interval = 0.002\ncheckpoint_interval = 0.002\n";

struct Scene {
    CaseParams params;
    std::shared_ptr<const mesh::Mesh> mesh;
    std::string physics;
};

const Scene& scene() {
    static const Scene built = [] {
        const auto folder = fuzz::scratchFolder() / "case";
        std::filesystem::create_directories(folder);
        std::ofstream(folder / "mesh.msh") << kMesh;
        std::ofstream(folder / "case.toml") << kCase;
        Scene s;
        s.params = io::loadConfig(folder);
        s.mesh = io::loadCaseMesh(s.params);
        s.physics = io::physicsFingerprint(s.params);
        return s;
    }();
    return built;
}

// A fresh state per input, with the run loop's sections registered as io/CaseRun does.
void readInto(const std::filesystem::path& file) {
    const Scene& s = scene();
    graph::Simulation simulation(s.params, s.mesh);
    std::int32_t nextSnapshot = 0;
    const io::ProbeSampler sampler(s.params, simulation.state());
    io::RunStatistics statistics(sampler.columns(), s.params.output.statisticsFrom, 0);   // no voidage: no profile
    auto& sections = simulation.state().checkpointSections;
    sections.push_back({"io.output", [&](std::ostream& out) { graph::checkpoint::write(out, nextSnapshot); },
                        [&](std::istream& in) { nextSnapshot = graph::checkpoint::read<std::int32_t>(in); }});
    sections.push_back({"io.statistics", [&](std::ostream& out) { statistics.save(out); },
                        [&](std::istream& in) { statistics.load(in); }});
    io::readCheckpoint(file, simulation.state(), s.physics);
}

// The input with every checksum made right, as far as its framing parses (io/Checkpoint.hpp format).
std::string withChecksums(std::string bytes) {
    if (bytes.size() < 20) return bytes;
    std::size_t at = 12;
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + at, 4);
    at += 4;
    for (std::uint32_t s = 0; s < count && s < 64; ++s) {
        std::uint32_t nameLength = 0;
        if (bytes.size() < at + 4) break;
        std::memcpy(&nameLength, bytes.data() + at, 4);
        at += 4;
        if (bytes.size() - at < nameLength + std::size_t{8}) break;
        at += nameLength;
        std::uint64_t length = 0;
        std::memcpy(&length, bytes.data() + at, 8);
        at += 8;
        if (bytes.size() - at < 4 || length > bytes.size() - at - 4) break;
        const std::uint32_t crc = io::Crc32::of(std::string_view(bytes).substr(at, length));
        at += length;
        std::memcpy(bytes.data() + at, &crc, 4);
        at += 4;
    }
    const std::uint32_t crc = io::Crc32::of(std::string_view(bytes).substr(0, bytes.size() - 4));
    std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
    return bytes;
}

void readGuarded(const std::filesystem::path& file) {
    try {
        readInto(file);
        if (std::getenv("CGDEM_FUZZ_VERBOSE")) std::fprintf(stderr, "%s: restored\n", file.c_str());
    } catch (const InputError& error) {
        // CGDEM_FUZZ_VERBOSE=1 shows why an input was refused (e.g. to see that a seed is accepted).
        if (std::getenv("CGDEM_FUZZ_VERBOSE")) std::fprintf(stderr, "%s\n", error.what());
    } catch (const std::exception& error) {
        fuzz::defect("not an InputError", &error);
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    scene();
    readGuarded(fuzz::writeInput("checkpoint.bin", data, size));
    const std::string repaired = withChecksums(std::string(reinterpret_cast<const char*>(data), size));
    readGuarded(fuzz::writeInput("repaired.bin", reinterpret_cast<const std::uint8_t*>(repaired.data()), repaired.size()));
    return 0;
}
