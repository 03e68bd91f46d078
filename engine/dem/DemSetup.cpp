#include "engine/dem/DemSetup.hpp"

#include <cmath>
#include <algorithm>
#include <random>
#include <regex>

#include <fmt/format.h>

#include "engine/dem/BedVoidage.hpp"
#include "engine/dem/DemCheckpoint.hpp"
#include "engine/dem/Filling.hpp"
#include "engine/dem/SizeDistribution.hpp"
#include "engine/dem/WallContacts.hpp"
#include "mesh/InputError.hpp"
#include "mesh/PointLocator.hpp"
#include "mesh/WallSurface.hpp"

namespace cgdem::dem {

std::size_t parcelCount(const ParticleParams& particles, double scaleFactor) {
    if (particles.countOf == CountOf::Parcels) return static_cast<std::size_t>(particles.count);
    return static_cast<std::size_t>(std::llround(static_cast<double>(particles.count) / std::pow(scaleFactor, 3)));
}

namespace {
// The primary diameter of each parcel to insert, largest first. Size classes of their own l hold n_c / l_c³
// parcels per primary of the whole (n_c the classes' number fractions of primaries), so their parcels are
// allotted by those weights; `count` is of primaries (divided by the classes' l³) or of parcels.
std::vector<double> parcelDiameters(const DemSystem& dem, const ParticleParams& particles) {
    const SizeDistribution sizes = SizeDistribution::fromParams(particles);
    if (dem.settings().classScaleFactors.empty())
        return sizes.sample(parcelCount(particles, dem.settings().coarseGraining.scaleFactor), particles.seed);
    const std::vector<double>& diameters = sizes.classDiameters();
    std::vector<double> weights;
    double parcelsPerPrimary = 0.0;
    for (std::size_t c = 0; c < diameters.size(); ++c) {
        weights.push_back(sizes.classNumberFractions()[c] / std::pow(dem.scaleFactorOf(diameters[c]), 3));
        parcelsPerPrimary += weights.back();
    }
    for (double& w : weights) w /= parcelsPerPrimary;
    const std::size_t count =
        particles.countOf == CountOf::Parcels
            ? static_cast<std::size_t>(particles.count)
            : static_cast<std::size_t>(std::llround(static_cast<double>(particles.count) * parcelsPerPrimary));
    return SizeDistribution::classes(diameters, weights, DistributionBasis::Number).sample(count, particles.seed);
}
} // namespace

void fillFromParams(DemSystem& dem, const CaseParams& params, const mesh::Mesh& mesh) {
    const ParticleParams& particles = *params.particles;
    const std::vector<double> diameters = parcelDiameters(dem, particles);
    if (diameters.empty()) return;
    Vec3 lo = mesh.points.front(), hi = lo;
    for (const Vec3& p : mesh.points) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
    FillBox box{lo, hi};
    const std::string number = R"(\s*([-+0-9.eE]+)\s*)";
    const std::regex boxPattern(R"(\s*box\s*\[)" + number + "," + number + "," + number + R"(\]\s*\[)" + number + "," +
                                number + "," + number + R"(\]\s*)");
    const std::regex belowPattern(R"(\s*below)" + number);
    std::smatch match;
    if (std::regex_match(particles.fill, match, boxPattern)) {
        box.lower = Vec3(std::stod(match[1]), std::stod(match[2]), std::stod(match[3]));
        box.upper = Vec3(std::stod(match[4]), std::stod(match[5]), std::stod(match[6]));
        box.lower = box.lower.cwiseMax(lo);
        box.upper = box.upper.cwiseMin(hi);
    } else if (std::regex_match(particles.fill, match, belowPattern)) {
        box.upper.z() = std::min(hi.z(), std::stod(match[1]));
    } else {
        throw InputError(fmt::format("particles.fill = \"{}\": expected \"box [x0,y0,z0] [x1,y1,z1]\" or \"below <z>\"", particles.fill));
    }
    if (!(box.upper.array() > box.lower.array()).all())
        throw InputError(fmt::format("particles.fill = \"{}\": the region does not overlap the mesh", particles.fill));

    const mesh::PointLocator locator(mesh);
    // A parcel starts inside the domain and clear of its whole boundary: its centre lies in a cell and no
    // boundary triangle comes closer than its radius. (Sampling points of the sphere is not enough: on the
    // flat facets of a curved wall a sphere bulges through between the samples, by up to 0.18 r, and starts
    // with a wall overlap of several % of its diameter.)
    std::vector<std::string> patchNames;
    for (const mesh::Patch& patch : mesh.patches) patchNames.push_back(patch.name);
    const mesh::WallSurface boundary(mesh, patchNames);
    std::vector<mesh::Index> nearby;
    auto inside = [&](const Vec3& centre, double radius) {
        if (locator.locate(centre) < 0) return false;
        boundary.query(centre, radius, nearby);
        for (const mesh::Index t : nearby) {
            const auto& tv = boundary.triangleVertices[t];
            const ClosestPoint q = closestPointOnTriangle(centre, boundary.vertices[tv[0]], boundary.vertices[tv[1]],
                                                          boundary.vertices[tv[2]]);
            if ((q.point - centre).squaredNorm() < radius * radius) return false;
        }
        return true;
    };
    std::string where = particles.fillWhere;
    if (!where.empty()) where += where.back() == ':' ? " " : ": ";
    const bool isBox = particles.fill.find("box") != std::string::npos;
    const std::string region = isBox ? fmt::format("the box clipped to the mesh's bounds, [{:.4g}, {:.4g}, {:.4g}] - [{:.4g}, {:.4g}, {:.4g}] m",
                                                   box.lower.x(), box.lower.y(), box.lower.z(), box.upper.x(), box.upper.y(), box.upper.z())
                                     : fmt::format("the mesh below z = {:.4g} m", box.upper.z());
    try {
        if (particles.fillPattern == FillPattern::Lattice)
            fillLattice(dem, box, diameters, particles.fillSolidsFraction, particles.seed, inside);
        else
            fillBox(dem, box, diameters, particles.seed, 200, inside);
    } catch (const InputError& error) {
        std::string message = fmt::format("{}particles.fill = \"{}\": {} (the region: {})", where, particles.fill, error.what(), region);
        // How much of the region can hold a parcel centre: uniform samples (fixed seed) tested as the fill
        // tests its candidates. A box sticking out of a curved mesh loses that share of its volume.
        std::mt19937_64 rng(1);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        double radius = 0.0;
        for (const double d0 : diameters) radius = std::max(radius, 0.5 * dem.scaleFactorOf(d0) * d0);
        const int samples = 4000;
        int usable = 0;
        for (int k = 0; k < samples; ++k) {
            Vec3 x;
            for (int axis = 0; axis < 3; ++axis) x[axis] = box.lower[axis] + unit(rng) * (box.upper[axis] - box.lower[axis]);
            usable += inside(x, radius);
        }
        const double volume = (box.upper - box.lower).prod(), share = static_cast<double>(usable) / samples;
        message += fmt::format("; about {:.0f} % of the region ({:.3g} of {:.3g} m3) lies inside the mesh and a parcel "
                               "radius from its boundary", 100.0 * share, share * volume, volume);
        if (isBox && share < 0.95) message += ": the box reaches beyond the mesh (a curved wall?); fill = \"below <z>\" follows the mesh's own shape";
        throw InputError(message);
    }
}

namespace {
// Flattened views of Vec3 columns (Eigen::Vector3d is three contiguous doubles).
std::span<const double> flat(const std::vector<Vec3>& v) { return {v.empty() ? nullptr : v.front().data(), 3 * v.size()}; }
} // namespace

DemSystem& demSystemOf(const CaseParams& params, graph::SimulationState& state) {
    if (DemSystem* existing = state.find<DemSystem>()) return *existing;
    DemSystem& dem = state.emplace<DemSystem>(DemSettings::fromParams(params), state.fields);
    if (state.mesh) fillFromParams(dem, params, *state.mesh);
    state.demDt = dem.settings().dt;
    // The parcel and pair columns are reported with the store's fields; this is the rest (neighbour list, ...).
    state.memory.push_back({"dem", [&dem] { return dem.structureBytes(); }});
    registerDemCheckpoint(state, dem);

    // Output: the parcel columns with an output name (ParcelArrays.cpp) and what is derived from them. The
    // contacts' share (pairs and walls) of the force: without gravity and the gas's pressure force; the drag
    // is an array of its own in coupled runs.
    state.parcelPositions = [&dem] { return flat(dem.parcels.position); };
    auto contactForce = std::make_shared<std::vector<double>>();
    state.fields.declareDerived(graph::fieldSpec("dem.contact_force", "dem", graph::Location::Parcel, "N", "contact_force"), 3, [&dem, contactForce] {
        const Vec3 g = dem.settings().gravity;
        contactForce->resize(3 * dem.parcels.size());
        for (std::size_t i = 0; i < dem.parcels.size(); ++i) {
            Vec3 f = dem.parcels.force[i] - dem.parcels.mass[i] * g;
            if (dem.fluid.enabled()) f -= dem.fluid.heldForce()[i];
            for (int d = 0; d < 3; ++d) (*contactForce)[3 * i + d] = f[d];
        }
        return std::span<const double>(*contactForce);
    });

    // Summary: counts that must balance, and health.
    auto& counts = state.summaryCounts;
    counts["parcels"] = [&dem] { return static_cast<long long>(dem.parcels.size()); };
    counts["conservation.parcels_inserted"] = [&dem] { return dem.counters.inserted; };
    counts["conservation.parcels_exited"] = [&dem] { return dem.counters.exited; };
    counts["conservation.parcels_lost"] = [&dem] { return dem.counters.lost; };
    auto& summary = state.summaryValues;
    summary["particles_represented"] = [&dem] {
        double sum = 0.0;
        for (double l : dem.parcels.scaleFactor) sum += l * l * l;
        return sum;
    };
    summary["scale_factor"] = [&dem] { return dem.settings().coarseGraining.scaleFactor; };
    // The density the parcels carry: the particles', or ρ_g + (ρ_p − ρ_g)/l under Π scaling.
    summary["particles.parcel_density_kg_m3"] = [&dem] { return dem.settings().density; };
    // Sauter mean of the primaries the parcels hold (each parcel l³ primaries of its d0): checks a size distribution.
    summary["particles.sauter_diameter_m"] = [&dem] {
        double cubes = 0.0, squares = 0.0;
        for (std::size_t i = 0; i < dem.parcels.size(); ++i) {
            const double d0 = dem.parcels.primaryDiameter[i], n = std::pow(dem.parcels.scaleFactor[i], 3);
            cubes += n * d0 * d0 * d0;
            squares += n * d0 * d0;
        }
        return squares > 0.0 ? cubes / squares : 0.0;
    };
    summary["health.max_overlap_rel"] = [&dem] { return dem.maxOverlapRelative(); };
    summary["dem.kinetic_energy_j"] = [&dem] { return dem.kineticEnergy(); };
    // Sub-steps computed by this process (not checkpointed): a restarted run reports only its own part.
    summary["dem.steps_in_process"] = [&dem] { return static_cast<double>(dem.stepsInProcess()); };
    if (state.mesh) {
        // The bed at the end of the run (engine/dem/BedVoidage.hpp, Jurtz Eq. 7): a pure-DEM settling case
        // reports its packing as bed.settled_*; a fluidized bed is not settled, so there the same measure of
        // the last state is bed.final_* (the results block gives the time-averaged bed).
        std::shared_ptr<const mesh::Mesh> mesh = state.mesh;
        const std::string prefix = params.gas ? "bed.final_" : "bed.settled_";
        summary[prefix + "height_m"] = [&dem, mesh] { return measureBed(dem.parcels, *mesh).meanHeight; };
        summary[prefix + "voidage"] = [&dem, mesh] { return measureBed(dem.parcels, *mesh).voidage; };
    }
    return dem;
}

} // namespace cgdem::dem
