#include "engine/coupling/ParcelDrag.hpp"

#include <cmath>

namespace cgdem::coupling {

double implicitSlip(double target, double rate, const CoefficientOfSlip& coefficient) {
    if (!(target > 0.0)) return 0.0;
    const auto residual = [&](double s) { return s * (1.0 + rate * coefficient(s)) - target; };
    // Bracket [lo, hi] with residual(lo) ≤ 0 ≤ residual(hi); start the secant from the lagged answer.
    double lo = 0.0, hi = target, fLo = -target, fHi = residual(hi);
    if (fHi <= 0.0) return hi;   // rate K = 0
    double s = target / (1.0 + rate * coefficient(target));
    const double tolerance = 1e-12 * target;
    int side = 0;   // Illinois modification: halve the stale end's residual when one end repeats
    for (int k = 0; k < 100 && hi - lo > tolerance; ++k) {
        const double f = residual(s);
        if (std::abs(f) <= tolerance) return s;
        if (f < 0.0) {
            lo = s; fLo = f;
            if (side == -1) fHi *= 0.5;
            side = -1;
        } else {
            hi = s; fHi = f;
            if (side == 1) fLo *= 0.5;
            side = 1;
        }
        s = lo - fLo * (hi - lo) / (fHi - fLo);
        if (!(s > lo && s < hi)) s = 0.5 * (lo + hi);
    }
    return s;
}

ParcelDragResult parcelDrag(const ParcelDragInput& in, const CoefficientOfSlip& coefficient, double dt, bool implicit) {
    ParcelDragResult out;
    const Vec3 slip = in.gasVelocity - in.velocity;
    if (!implicit || in.mass <= 0.0) {
        out.slip = slip.norm();
        out.coefficient = coefficient(out.slip);
        out.force = out.coefficient * slip;
        out.gasSource = out.coefficient * in.velocity;
        return out;
    }
    const double rate = dt / in.mass;
    const Vec3 undragged = slip - rate * in.otherForce;   // w*: the slip after a step without drag
    out.slip = implicitSlip(undragged.norm(), rate, coefficient);
    const double k = coefficient(out.slip), a = k * rate;
    out.force = k / (1.0 + a) * slip - a / (1.0 + a) * in.otherForce;
    // The gas's linearisation about the gas velocity u^n of this prediction: −F_drag − K (u − u^n).
    out.coefficient = k;
    out.gasSource = k * in.gasVelocity - out.force;
    return out;
}

} // namespace cgdem::coupling
