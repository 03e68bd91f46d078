#include "engine/gas/GasSettings.hpp"

#include <fmt/format.h>

#include "mesh/InputError.hpp"

namespace cgdem::gas {

GasSettings GasSettings::fromParams(const GasParams& params, const Vector3& gravity, const std::string& configName,
                                    bool coupled) {
    GasSettings settings;
    if (params.turbulence == "realizable_k_epsilon") settings.turbulence = TurbulenceModel::RealizableKEpsilon;
    else if (params.turbulence != "laminar")
        throw InputError(fmt::format("{}: gas.turbulence = \"{}\": unknown turbulence model; valid: laminar, realizable_k_epsilon",
                                     configName, params.turbulence));
    settings.turbulenceIntensity = params.turbulenceIntensity;
    settings.turbulenceLengthScale = params.turbulenceLengthScale;
    settings.density = params.density;
    settings.viscosity = params.viscosity;
    settings.gravity = Vec3(gravity[0], gravity[1], gravity[2]);
    settings.model = params.momentumModel == "B" ? MomentumModel::B : MomentumModel::A;
    settings.convection = params.convection == "upwind" ? ConvectionScheme::Upwind : ConvectionScheme::VanLeer;
    settings.gradient = params.gradient == "linear"      ? GradientChoice::Linear
                        : params.gradient == "quadratic" ? GradientChoice::Quadratic
                                                         : GradientChoice::Auto;
    settings.velocityUpdate = params.velocityUpdate == "face_flux" || (params.velocityUpdate == "auto" && coupled)
                                  ? VelocityUpdate::FaceFlux
                                  : VelocityUpdate::CellGradient;
    settings.momentumPredictor = params.momentumPredictor == "on";
    settings.timeScheme = params.timeScheme == "bdf2" ? TimeScheme::Bdf2 : TimeScheme::Euler;
    settings.correctors = params.correctors;
    settings.outerCorrectors = params.outerCorrectors;
    settings.nonOrthogonalCorrectors = params.nonOrthogonalCorrectors;
    settings.velocityRelaxation = params.velocityRelaxation;
    settings.pressureRelaxation = params.pressureRelaxation;
    settings.pressureSolver.tolerance = params.pressureTolerance;
    settings.pressureReduction = params.pressureReduction;
    settings.pressurePreconditioner = params.pressurePreconditioner == "jacobi" ? PressurePreconditioner::Jacobi
                                      : params.pressurePreconditioner == "incomplete_cholesky"
                                          ? PressurePreconditioner::BlockIncompleteCholesky
                                      : params.pressurePreconditioner == "two_level" ? PressurePreconditioner::TwoLevelAggregation
                                                                                     : PressurePreconditioner::Auto;
    return settings;
}

} // namespace cgdem::gas
