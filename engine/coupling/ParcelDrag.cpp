#include "engine/coupling/ParcelDrag.hpp"

namespace cgdem::coupling {

ParcelDragResult parcelDrag(const ParcelDragInput& in, double dt, bool implicit) {
    ParcelDragResult out;
    if (!implicit || in.mass <= 0.0) {
        out.coefficient = in.coefficient;
        out.force = in.coefficient * (in.gasVelocity - in.velocity);
        out.gasSource = in.coefficient * in.velocity;
        return out;
    }
    const double a = in.coefficient * dt / in.mass;
    out.coefficient = in.coefficient / (1.0 + a);
    const Vec3 relaxation = a / (1.0 + a) * in.otherForce;
    out.force = out.coefficient * (in.gasVelocity - in.velocity) - relaxation;
    out.gasSource = out.coefficient * in.velocity + relaxation;
    return out;
}

} // namespace cgdem::coupling
