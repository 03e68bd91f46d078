#include "engine/gas/GasState.hpp"

namespace cgdem::gas {

GasState::GasState(long cells, long faces, long boundaryFaces)
    : velocity(VectorField::Zero(cells, 3)), velocityOld(VectorField::Zero(cells, 3)),
      velocityOldOld(VectorField::Zero(cells, 3)), pressure(ScalarField::Zero(cells)), flux(faces, 0.0),
      fluxOld(faces, 0.0), fluxOldOld(faces, 0.0), voidage(ScalarField::Ones(cells)), voidageOld(ScalarField::Ones(cells)),
      voidageOldOld(ScalarField::Ones(cells)), faceVoidage(faces, 1.0), exchangeCoefficient(ScalarField::Zero(cells)),
      exchangeSource(VectorField::Zero(cells, 3)), boundaryVelocity(VectorField::Zero(boundaryFaces, 3)) {}

std::size_t GasState::memoryBytes() const {
    const std::size_t cells = static_cast<std::size_t>(pressure.size());
    const std::size_t faces = flux.size();
    return sizeof(double) * (cells * (3 * 3 + 1 + 3 + 1 + 3) + faces * 4 +
                             static_cast<std::size_t>(boundaryVelocity.size() + voidageRate.size()));
}

} // namespace cgdem::gas
