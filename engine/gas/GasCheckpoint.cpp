// The gas solver's checkpoint section: what is not a field of the store (whose section holds every time
// level the next step reads): the fixed-flux boundary pressure, which the first momentum solve of the next
// step reads through the pressure gradient, whether the face voidage is prescribed, and the step count.
// Matrices, gradients and imbalances are rebuilt from these.
#include <algorithm>
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "engine/gas/GasSolver.hpp"
#include "engine/graph/CheckpointStream.hpp"

namespace cgdem::gas {

namespace {
namespace ck = graph::checkpoint;

void readVector(std::istream& in, std::vector<double>& values, const char* name) {
    std::vector<double> stored = ck::readVector<double>(in);
    if (stored.size() != values.size())
        throw std::runtime_error(std::string("gas checkpoint: field '") + name + "' has " + std::to_string(stored.size()) +
                                 " values, the mesh needs " + std::to_string(values.size()));
    values = std::move(stored);
}
} // namespace

void GasSolver::saveCheckpoint(std::ostream& out) const {
    // The fields (every time level of u, p_rgh, fluxes and voidage, the face voidage, the exchange fields,
    // the boundary values, the solids-flux rate) are the field store's section, restored before this one.
    const GasState& s = state_;
    ck::write<std::uint8_t>(out, s.faceVoidageGiven ? 1 : 0);
    ck::write<std::int64_t>(out, s.steps);
    ck::writeVector(out, boundaryPressure_);
}

void GasSolver::loadCheckpoint(std::istream& in) {
    GasState& s = state_;
    s.faceVoidageGiven = ck::read<std::uint8_t>(in) != 0;
    s.steps = static_cast<long>(ck::read<std::int64_t>(in));
    readVector(in, boundaryPressure_, "boundary_pressure");
    if (s.voidageRate.size() != 0 && s.voidageRate.size() != s.voidage.size())
        throw std::runtime_error("gas checkpoint: field 'voidage_rate' has " + std::to_string(s.voidageRate.size()) +
                                 " values, the mesh needs 0 or " + std::to_string(s.voidage.size()));
}

} // namespace cgdem::gas
