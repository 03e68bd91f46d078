// libFuzzer target: the .msh path of a case (MshPrecheck, then gmsh through GmshReader, then MeshBuilder)
// on arbitrary bytes as mesh.msh. MshPrecheck exists to refuse what gmsh would misread or allocate for;
// a crash inside gmsh on an input that passed it is a gap in the pre-check.
#include "FuzzSupport.hpp"
#include "io/CaseMesh.hpp"
#include "mesh/InputError.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace cgdem;
    const auto file = fuzz::writeInput("mesh.msh", data, size);
    try {
        const mesh::Mesh mesh = io::loadMeshFile(file, 0.0, "auto", size % 2 == 1);
        if (mesh.nCells() <= 0 || !(mesh.totalVolume() > 0.0)) fuzz::defect("a mesh without volume was accepted", nullptr);
    } catch (const InputError&) {
    } catch (const std::exception& error) {
        fuzz::defect("not an InputError", &error);
    }
    return 0;
}
