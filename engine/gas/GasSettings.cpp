#include "engine/gas/GasSettings.hpp"

namespace cgdem::gas {

GasSettings GasSettings::fromParams(const GasParams& params, const Vector3& gravity, const std::string& /*configName*/,
                                    bool coupled) {
    GasSettings settings;
    settings.turbulence = params.turbulence;
    settings.turbulenceIntensity = params.turbulenceIntensity;
    settings.turbulenceLengthScale = params.turbulenceLengthScale;
    settings.density = params.density;
    settings.viscosity = params.viscosity;
    settings.gravity = Vec3(gravity[0], gravity[1], gravity[2]);
    settings.model = params.momentumModel;
    settings.convection = params.convection;
    settings.gradient = params.gradient;
    settings.velocityUpdate = params.velocityUpdate == VelocityUpdate::FaceFlux ||
                                      (params.velocityUpdate == VelocityUpdate::Auto && coupled)
                                  ? VelocityUpdate::FaceFlux
                                  : VelocityUpdate::CellGradient;
    settings.momentumPredictor = params.momentumPredictor == MomentumPredictor::On;
    settings.timeScheme = params.timeScheme;
    settings.correctors = params.correctors;
    settings.outerCorrectors = params.outerCorrectors;
    settings.nonOrthogonalCorrectors = params.nonOrthogonalCorrectors;
    settings.velocityRelaxation = params.velocityRelaxation;
    settings.pressureRelaxation = params.pressureRelaxation;
    settings.pressureSolver.tolerance = params.pressureTolerance;
    settings.pressureReduction = params.pressureReduction;
    settings.pressurePreconditioner = params.pressurePreconditioner;
    return settings;
}

} // namespace cgdem::gas
