#include "engine/gas/GasBoundary.hpp"

#include <fmt/format.h>

#include "mesh/InputError.hpp"

namespace cgdem::gas {

GasBoundary GasBoundary::fromParams(const mesh::Mesh& mesh, const std::vector<BoundaryParams>& boundaries,
                                    double density, const std::string& configName) {
    GasBoundary result;
    result.patches.resize(mesh.patches.size());
    std::vector<bool> assigned(mesh.patches.size(), false);
    for (const BoundaryParams& boundary : boundaries) {
        const int patch = mesh.findPatch(boundary.name);
        if (patch < 0)
            throw InputError(fmt::format("{}:{}: [boundary.{}]: the mesh {} has no physical surface group '{}'",
                                         configName, boundary.line, boundary.name, mesh.source, boundary.name));
        PatchCondition& condition = result.patches[patch];
        condition.kind = boundary.type;
        if (condition.kind == BoundaryKind::VelocityInlet) {
            if (boundary.velocity) condition.superficialVelocity = Vec3((*boundary.velocity)[0], (*boundary.velocity)[1], (*boundary.velocity)[2]);
            else if (boundary.normalVelocity) {
                condition.normalInflow = true;
                condition.normalSuperficialSpeed = *boundary.normalVelocity;
            } else {
                throw InputError(fmt::format("{}:{}: [boundary.{}]: velocity_inlet needs 'velocity' or 'normal_velocity'",
                                             configName, boundary.line, boundary.name));
            }
        } else if (condition.kind == BoundaryKind::MassFlowInlet) {
            const double area = mesh.patchArea(patch);
            if (!(area > 0.0))
                throw InputError(fmt::format("{}:{}: [boundary.{}]: mass_flow_inlet on a patch of zero area",
                                             configName, boundary.line, boundary.name));
            condition.normalInflow = true;
            condition.normalSuperficialSpeed = boundary.massFlow.value_or(0.0) / (density * area);
        } else if (condition.kind == BoundaryKind::PressureOutlet) {
            condition.pressure = boundary.pressure;
        }
        assigned[patch] = true;
    }
    for (std::size_t p = 0; p < mesh.patches.size(); ++p)
        if (!assigned[p] && mesh.patches[p].size > 0)
            throw InputError(fmt::format("{}: mesh {} boundary group '{}': no [boundary.{}] condition in the config "
                                         "(expected type = velocity_inlet | mass_flow_inlet | pressure_outlet | wall | slip_wall)",
                                         configName, mesh.source, mesh.patches[p].name, mesh.patches[p].name));
    return result;
}

bool GasBoundary::hasPressureOutlet() const {
    for (const auto& p : patches) if (p.kind == BoundaryKind::PressureOutlet) return true;
    return false;
}

} // namespace cgdem::gas
