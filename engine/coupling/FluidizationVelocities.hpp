#pragma once
// The two velocities a user sets a bed's inflow against, for the primary particles of a scene: minimum
// fluidization after Wen & Yu (1966), Re_mf = sqrt(33.7² + 0.0408 Ar) − 33.7 with the Archimedes number
// Ar = d³ ρ_g (ρ_p − ρ_g) g / μ², and the single-particle terminal velocity from the Schiller & Naumann
// (1933) drag coefficient C_d = 24/Re (1 + 0.15 Re^0.687) up to Re = 1000, 0.44 above (the law Gidaspow's
// dilute branch uses).
namespace cgdem::coupling {

struct FluidizationInputs {
    double particleDiameter = 0.0;   // [m]
    double particleDensity = 0.0;    // [kg/m3]
    double gasDensity = 0.0;         // [kg/m3]
    double gasViscosity = 0.0;       // dynamic [Pa s]
    double gravity = 9.81;           // |g| [m/s2]
};

double archimedesNumber(const FluidizationInputs& in);
double minimumFluidizationVelocityWenYu(const FluidizationInputs& in);   // [m/s]
double terminalVelocitySchillerNaumann(const FluidizationInputs& in);    // [m/s]

} // namespace cgdem::coupling
