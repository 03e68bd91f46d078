// The gas solver's checkpoint section: the state of every time level the next step reads (u, p_rgh,
// face fluxes and voidage at n+1, n, n-1, the face voidage, the exchange fields of the coupling, the
// boundary values), the fixed-flux boundary pressure, which the first momentum solve of the next step
// reads through the pressure gradient, and the solids-flux voidage rate when the coupling gives one.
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

template <class Matrix>
void writeMatrix(std::ostream& out, const Matrix& values) {
    ck::writeVector(out, std::vector<double>(values.data(), values.data() + values.size()));
}

template <class Matrix>
void readMatrix(std::istream& in, Matrix& values, const char* name) {
    const std::vector<double> stored = ck::readVector<double>(in);
    if (static_cast<long>(stored.size()) != static_cast<long>(values.size()))
        throw std::runtime_error(std::string("gas checkpoint: field '") + name + "' has " + std::to_string(stored.size()) +
                                 " values, the mesh needs " + std::to_string(values.size()));
    std::copy(stored.begin(), stored.end(), values.data());
}

void readVector(std::istream& in, std::vector<double>& values, const char* name) {
    std::vector<double> stored = ck::readVector<double>(in);
    if (stored.size() != values.size())
        throw std::runtime_error(std::string("gas checkpoint: field '") + name + "' has " + std::to_string(stored.size()) +
                                 " values, the mesh needs " + std::to_string(values.size()));
    values = std::move(stored);
}
} // namespace

void GasSolver::saveCheckpoint(std::ostream& out) const {
    const GasState& s = state_;
    writeMatrix(out, s.velocity);
    writeMatrix(out, s.velocityOld);
    writeMatrix(out, s.velocityOldOld);
    writeMatrix(out, s.pressure);
    ck::writeVector(out, s.flux);
    ck::writeVector(out, s.fluxOld);
    ck::writeVector(out, s.fluxOldOld);
    writeMatrix(out, s.voidage);
    writeMatrix(out, s.voidageOld);
    writeMatrix(out, s.voidageOldOld);
    ck::writeVector(out, s.faceVoidage);
    ck::write<std::uint8_t>(out, s.faceVoidageGiven ? 1 : 0);
    writeMatrix(out, s.exchangeCoefficient);
    writeMatrix(out, s.exchangeSource);
    writeMatrix(out, s.boundaryVelocity);
    ck::write<std::int64_t>(out, s.steps);
    ck::writeVector(out, boundaryPressure_);
    writeMatrix(out, s.voidageRate);
}

void GasSolver::loadCheckpoint(std::istream& in) {
    GasState& s = state_;
    readMatrix(in, s.velocity, "velocity");
    readMatrix(in, s.velocityOld, "velocity_old");
    readMatrix(in, s.velocityOldOld, "velocity_old_old");
    readMatrix(in, s.pressure, "pressure");
    readVector(in, s.flux, "flux");
    readVector(in, s.fluxOld, "flux_old");
    readVector(in, s.fluxOldOld, "flux_old_old");
    readMatrix(in, s.voidage, "voidage");
    readMatrix(in, s.voidageOld, "voidage_old");
    readMatrix(in, s.voidageOldOld, "voidage_old_old");
    readVector(in, s.faceVoidage, "face_voidage");
    s.faceVoidageGiven = ck::read<std::uint8_t>(in) != 0;
    readMatrix(in, s.exchangeCoefficient, "exchange_coefficient");
    readMatrix(in, s.exchangeSource, "exchange_source");
    readMatrix(in, s.boundaryVelocity, "boundary_velocity");
    s.steps = static_cast<long>(ck::read<std::int64_t>(in));
    readVector(in, boundaryPressure_, "boundary_pressure");
    // Empty unless the coupling gives the solids-flux rate.
    const std::vector<double> rate = ck::readVector<double>(in);
    if (!rate.empty() && static_cast<long>(rate.size()) != static_cast<long>(s.voidage.size()))
        throw std::runtime_error("gas checkpoint: field 'voidage_rate' has " + std::to_string(rate.size()) +
                                 " values, the mesh needs 0 or " + std::to_string(s.voidage.size()));
    s.voidageRate = Eigen::Map<const ScalarField>(rate.data(), static_cast<long>(rate.size()));
}

} // namespace cgdem::gas
