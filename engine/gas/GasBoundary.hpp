#pragma once
// Gas boundary conditions by mesh patch, from the case's [boundary.<group>] tables.
// Velocities given by the user are superficial (what a flow meter measures, U = eps u); the solver's
// velocity is interstitial, so an inlet face carries u_b = U / eps_b.
//   velocity_inlet   fixed u_b (vector, or normal speed into the domain); zero-gradient pressure
//   mass_flow_inlet  uniform normal superficial velocity m / (rho A_patch) into the domain
//   pressure_outlet  fixed static pressure on outflow, zero-gradient velocity; on backflow the ambient is a
//                    reservoir at rest (total pressure p + ½ ρ u_n² fixed) and only the normal component
//                    enters (no tangential momentum is drawn in)
//   wall             no slip; slip_wall: zero normal velocity, zero tangential stress
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "engine/gas/CellFields.hpp"
#include "engine/graph/CaseParams.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::gas {

using BoundaryKind = cgdem::BoundaryType;   // the config's boundary.<group>.type

struct PatchCondition {
    BoundaryKind kind = BoundaryKind::Wall;
    Vec3 superficialVelocity = Vec3::Zero();   // velocity_inlet with a vector
    bool normalInflow = false;                 // velocity_inlet with normal_velocity, and mass_flow_inlet
    double normalSuperficialSpeed = 0.0;       // [m/s] into the domain
    double pressure = 0.0;                     // pressure_outlet static gauge pressure [Pa]
    // Optional interstitial inlet velocity as a function of the face centre (verification and profiles);
    // overrides the uniform value of a velocity_inlet.
    std::function<Vec3(const Vec3&)> velocityProfile;
    // Optional inlet k [m2/s2] and dissipation rate [m2/s3] of the k–epsilon model as a function of the face
    // centre (verification: a recycled developed profile); overrides the intensity and length scale.
    std::function<std::array<double, 2>(const Vec3&)> turbulenceProfile;
};

struct GasBoundary {
    std::vector<PatchCondition> patches;   // indexed like mesh.patches

    // Throws InputError (naming the config file:line or the mesh patch) for a patch without a condition,
    // a condition for a group the mesh lacks, or a mass_flow_inlet on a patch of zero area.
    static GasBoundary fromParams(const mesh::Mesh& mesh, const std::vector<BoundaryParams>& boundaries,
                                  double density, const std::string& configName);
    bool hasPressureOutlet() const;
    const PatchCondition& of(const mesh::Mesh& mesh, mesh::Index face) const { return patches[mesh.patchOf(face)]; }
};

} // namespace cgdem::gas
