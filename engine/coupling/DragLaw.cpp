#include "engine/coupling/DragLaw.hpp"

#include <cmath>

namespace cgdem::coupling {

std::unique_ptr<DragLaw> makeDragLaw(const std::string& name, const std::string& key) {
    return DragLawRegistry::instance().create(name, key);
}

double dragWeight(DragScaling scaling, double scaleFactor) {
    switch (scaling) {
    case DragScaling::Cubic: return scaleFactor * scaleFactor * scaleFactor;
    case DragScaling::Square: return scaleFactor * scaleFactor;
    case DragScaling::Linear: return scaleFactor;
    }
    return scaleFactor * scaleFactor * scaleFactor;
}

double schillerNaumannCdRe(double reynolds) {
    if (reynolds <= 1000.0) return 24.0 * (1.0 + 0.15 * std::pow(reynolds, 0.687));
    return 0.44 * reynolds;
}

} // namespace cgdem::coupling
