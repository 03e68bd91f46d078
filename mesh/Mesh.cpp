#include "mesh/Mesh.hpp"

#include <algorithm>

namespace cgdem::mesh {

int Mesh::patchOf(Index face) const {
    if (face < nInternalFaces) return -1;
    // Patches are contiguous and ordered; there are few of them.
    for (std::size_t p = 0; p < patches.size(); ++p)
        if (face >= patches[p].start && face < patches[p].start + patches[p].size) return static_cast<int>(p);
    return -1;
}

int Mesh::findPatch(const std::string& name) const {
    for (std::size_t p = 0; p < patches.size(); ++p)
        if (patches[p].name == name) return static_cast<int>(p);
    return -1;
}

double Mesh::totalVolume() const {
    // Fixed-order sum: the same on every thread count.
    double sum = 0.0;
    for (double v : cellVolumes) sum += v;
    return sum;
}

double Mesh::patchArea(int patch) const {
    double sum = 0.0;
    const Patch& p = patches.at(static_cast<std::size_t>(patch));
    for (Index f = p.start; f < p.start + p.size; ++f) sum += faceAreas[f].norm();
    return sum;
}

std::size_t Mesh::memoryBytes() const {
    auto bytes = [](const auto& v) { return v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type); };
    return bytes(points) + bytes(cellTypes) + bytes(cellPointOffsets) + bytes(cellPoints) + bytes(cellFaceOffsets) +
           bytes(cellFaces) + bytes(facePointOffsets) + bytes(facePoints) + bytes(owner) + bytes(neighbour) +
           bytes(cellVolumes) + bytes(cellCentres) + bytes(faceAreas) + bytes(faceCentres) + bytes(faceWeights);
}

} // namespace cgdem::mesh
