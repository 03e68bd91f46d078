#include "engine/gas/GasState.hpp"

namespace cgdem::gas {

namespace {
graph::FieldSpec spec(const char* name, graph::Location location, const char* unit) {
    graph::FieldSpec s;
    s.name = name;
    s.owner = "gas";
    s.location = location;
    s.checkpointed = true;   // every time level the next step reads
    s.unit = unit;
    return s;
}
VectorField& vectors(graph::FieldStore& store, const char* name, graph::Location location, long n, const char* unit) {
    return store.declareValue<VectorField>(spec(name, location, unit), VectorField::Zero(n, 3)).get();
}
ScalarField& scalars(graph::FieldStore& store, const char* name, long n, double initial, const char* unit) {
    return store.declareValue<ScalarField>(spec(name, graph::Location::Cell, unit), ScalarField::Constant(n, initial)).get();
}
std::vector<double>& faces(graph::FieldStore& store, const char* name, long n, double initial, const char* unit) {
    return store.declare<double>(spec(name, graph::Location::Face, unit), static_cast<std::size_t>(n), initial).values();
}
} // namespace

GasState::GasState(graph::FieldStore& store, long cells, long nFaces, long boundaryFaces)
    : velocity(vectors(store, "gas.velocity", graph::Location::Cell, cells, "m/s")),
      velocityOld(vectors(store, "gas.velocity_old", graph::Location::Cell, cells, "m/s")),
      velocityOldOld(vectors(store, "gas.velocity_old_old", graph::Location::Cell, cells, "m/s")),
      pressure(scalars(store, "gas.pressure", cells, 0.0, "Pa")),
      flux(faces(store, "gas.flux", nFaces, 0.0, "m3/s")),
      fluxOld(faces(store, "gas.flux_old", nFaces, 0.0, "m3/s")),
      fluxOldOld(faces(store, "gas.flux_old_old", nFaces, 0.0, "m3/s")),
      voidage(scalars(store, "gas.voidage", cells, 1.0, "1")),
      voidageOld(scalars(store, "gas.voidage_old", cells, 1.0, "1")),
      voidageOldOld(scalars(store, "gas.voidage_old_old", cells, 1.0, "1")),
      faceVoidage(faces(store, "gas.face_voidage", nFaces, 1.0, "1")),
      voidageRate(scalars(store, "gas.voidage_rate", 0, 0.0, "1/s")),
      exchangeCoefficient(scalars(store, "gas.exchange_coefficient", cells, 0.0, "kg/(m3 s)")),
      exchangeSource(vectors(store, "gas.exchange_source", graph::Location::Cell, cells, "N/m3")),
      boundaryVelocity(vectors(store, "gas.boundary_velocity", graph::Location::BoundaryFace, boundaryFaces, "m/s")) {}

std::size_t GasState::memoryBytes() const {
    const std::size_t cells = static_cast<std::size_t>(pressure.size());
    const std::size_t faceCount = flux.size();
    return sizeof(double) * (cells * (3 * 3 + 1 + 3 + 1 + 3) + faceCount * 4 +
                             static_cast<std::size_t>(boundaryVelocity.size() + voidageRate.size()));
}

} // namespace cgdem::gas
