// libFuzzer target: the .msh path of a case (MshPrecheck, then gmsh in its child process through
// GmshReader, then MeshBuilder) on arbitrary bytes as mesh.msh. Whatever gmsh does in the child, this
// process must get an InputError or a mesh with volume; a crash here is cgdem's own. A message of the form
// "gmsh stopped with ..." is a gap in the pre-check worth closing (it names no entity).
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
