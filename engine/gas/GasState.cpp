#include "engine/gas/GasState.hpp"

#include <string>

namespace cgdem::gas {

namespace {
// The VTK array names of the fields the snapshots show.
const char* outputNameOf(const std::string& name) {
    if (name == "gas.velocity") return "gas_velocity";
    if (name == "gas.voidage") return "voidage";
    if (name == "gas.exchange_coefficient") return "exchange_coefficient";
    return "";
}
graph::FieldSpec spec(const char* name, graph::Location location, const char* unit) {
    graph::FieldSpec s;
    s.name = name;
    s.outputName = outputNameOf(name);
    s.owner = "gas";
    s.location = location;
    s.checkpointed = true;   // every time level the next step reads
    s.unit = unit;
    return s;
}
} // namespace

GasState::GasState(graph::FieldStore& store, long cells, long faces, long boundaryFaces)
    : velocity(VectorField::Zero(cells, 3)), velocityOld(VectorField::Zero(cells, 3)),
      velocityOldOld(VectorField::Zero(cells, 3)), pressure(ScalarField::Zero(cells)), flux(faces, 0.0),
      fluxOld(faces, 0.0), fluxOldOld(faces, 0.0), voidage(ScalarField::Ones(cells)), voidageOld(ScalarField::Ones(cells)),
      voidageOldOld(ScalarField::Ones(cells)), faceVoidage(faces, 1.0), exchangeCoefficient(ScalarField::Zero(cells)),
      exchangeSource(VectorField::Zero(cells, 3)), boundaryVelocity(VectorField::Zero(boundaryFaces, 3)) {
    using graph::Location;
    store.adoptValue(spec("gas.velocity", Location::Cell, "m/s"), velocity);
    store.adoptValue(spec("gas.velocity_old", Location::Cell, "m/s"), velocityOld);
    store.adoptValue(spec("gas.velocity_old_old", Location::Cell, "m/s"), velocityOldOld);
    store.adoptValue(spec("gas.pressure", Location::Cell, "Pa"), pressure);
    store.adopt(spec("gas.flux", Location::Face, "m3/s"), flux);
    store.adopt(spec("gas.flux_old", Location::Face, "m3/s"), fluxOld);
    store.adopt(spec("gas.flux_old_old", Location::Face, "m3/s"), fluxOldOld);
    store.adoptValue(spec("gas.voidage", Location::Cell, "1"), voidage);
    store.adoptValue(spec("gas.voidage_old", Location::Cell, "1"), voidageOld);
    store.adoptValue(spec("gas.voidage_old_old", Location::Cell, "1"), voidageOldOld);
    store.adopt(spec("gas.face_voidage", Location::Face, "1"), faceVoidage);
    store.adoptValue(spec("gas.voidage_rate", Location::Cell, "1/s"), voidageRate);   // empty unless the coupling gives it
    store.adoptValue(spec("gas.exchange_coefficient", Location::Cell, "kg/(m3 s)"), exchangeCoefficient);
    store.adoptValue(spec("gas.exchange_source", Location::Cell, "N/m3"), exchangeSource);
    store.adoptValue(spec("gas.boundary_velocity", Location::BoundaryFace, "m/s"), boundaryVelocity);
}

std::size_t GasState::memoryBytes() const {
    const std::size_t cells = static_cast<std::size_t>(pressure.size());
    const std::size_t faceCount = flux.size();
    return sizeof(double) * (cells * (3 * 3 + 1 + 3 + 1 + 3) + faceCount * 4 +
                             static_cast<std::size_t>(boundaryVelocity.size() + voidageRate.size()));
}

} // namespace cgdem::gas
