#include "io/Probes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "mesh/InputError.hpp"

namespace cgdem::io {

namespace {
const std::string kDemKineticEnergy = "dem.kinetic_energy_j";
}

double meanBedHeight(std::span<const double> positions, std::span<const double> diameters, double bottom_m) {
    // Sums in parcel order, serially: the same value for any thread count.
    double weighted = 0.0, volume = 0.0;
    for (std::size_t i = 0; i < diameters.size(); ++i) {
        const double v = std::numbers::pi / 6.0 * diameters[i] * diameters[i] * diameters[i];
        weighted += v * (positions[3 * i + 2] - bottom_m);
        volume += v;
    }
    return volume > 0.0 ? 2.0 * weighted / volume : 0.0;
}

double totalKineticEnergy(std::span<const double> velocities, std::span<const double> masses) {
    double energy = 0.0;
    for (std::size_t i = 0; i < masses.size(); ++i) {
        const double* v = &velocities[3 * i];
        energy += 0.5 * masses[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
    return energy;
}

const graph::SimulationState::OutputField* findField(const std::vector<graph::SimulationState::OutputField>& fields,
                                                     const std::string& name) {
    for (const auto& f : fields)
        if (f.name == name && f.real) return &f;
    return nullptr;
}

ProbeSampler::ProbeSampler(const CaseParams& params, const graph::SimulationState& state) : state_(state) {
    const mesh::Mesh& mesh = *state.mesh;
    bottom_ = std::numeric_limits<double>::infinity();
    for (const auto& p : mesh.points) bottom_ = std::min(bottom_, p.z());
    const auto* pressure = findField(state.cellFields, "pressure");
    if (!params.output.probes.empty()) {
        if (!pressure)
            throw InputError(fmt::format("output.probe '{}': this scene publishes no gas pressure to probe (probes need [gas])",
                                         params.output.probes.front().name));
        const mesh::PointLocator locator(mesh);
        for (const ProbeParams& probe : params.output.probes) {
            const mesh::Vec3 point(probe.point[0], probe.point[1], probe.point[2]);
            const mesh::Index cell = locator.locate(point);
            if (cell < 0)
                throw InputError(fmt::format("output.probe '{}' at [{}, {}, {}]: outside the mesh", probe.name, probe.point[0],
                                             probe.point[1], probe.point[2]));
            probeCells_.push_back(cell);
            columns_.push_back(probe.name);
        }
        auto indexOf = [&](const std::string& name) {
            for (std::size_t k = 0; k < params.output.probes.size(); ++k)
                if (params.output.probes[k].name == name) return static_cast<int>(k);
            throw InputError(fmt::format("output.pressure_drop: no probe '{}'", name));
        };
        for (const auto& drop : params.output.pressureDrops) {
            drops_.emplace_back(indexOf(drop.from), indexOf(drop.to));
            columns_.push_back(drop.name);
        }
        pressureColumns_ = columns_;
    }
    const bool diameter = state.parcelPositions && findField(state.parcelFields, "diameter");
    bedHeight_ = diameter;
    if (params.particles) particleDensity_ = params.particles->density;
    kineticEnergy_ = findField(state.parcelFields, "velocity") &&
                     (findField(state.parcelFields, "mass") || (diameter && particleDensity_ > 0.0));
    minVoidage_ = findField(state.cellFields, "voidage") != nullptr;
    if (bedHeight_) columns_.push_back("bed_height_m");
    if (kineticEnergy_) columns_.push_back("kinetic_energy_j");
    if (minVoidage_) columns_.push_back("min_voidage");
}

std::vector<double> ProbeSampler::sample() const {
    std::vector<double> values;
    values.reserve(columns_.size());
    if (!probeCells_.empty()) {
        const auto pressure = findField(state_.cellFields, "pressure")->real();
        std::vector<double> p;
        for (const mesh::Index cell : probeCells_) p.push_back(pressure[static_cast<std::size_t>(cell)]);
        values.insert(values.end(), p.begin(), p.end());
        for (const auto& [from, to] : drops_) values.push_back(p[from] - p[to]);
    }
    std::span<const double> diameters;
    if (bedHeight_ || kineticEnergy_) {
        if (const auto* d = findField(state_.parcelFields, "diameter")) diameters = d->real();
    }
    if (bedHeight_) values.push_back(meanBedHeight(state_.parcelPositions(), diameters, bottom_));
    if (kineticEnergy_) {
        const auto velocities = findField(state_.parcelFields, "velocity")->real();
        // The DEM's own total, translational and rotational (its inertia is not an output array).
        if (const auto dem = state_.summaryValues.find(kDemKineticEnergy); dem != state_.summaryValues.end()) {
            values.push_back(dem->second());
        } else if (const auto* m = findField(state_.parcelFields, "mass")) {
            values.push_back(totalKineticEnergy(velocities, m->real()));
        } else {
            std::vector<double> masses(diameters.size());
            for (std::size_t i = 0; i < masses.size(); ++i)
                masses[i] = particleDensity_ * std::numbers::pi / 6.0 * diameters[i] * diameters[i] * diameters[i];
            values.push_back(totalKineticEnergy(velocities, masses));
        }
    }
    if (minVoidage_) {
        const auto voidage = findField(state_.cellFields, "voidage")->real();
        double lowest = std::numeric_limits<double>::infinity();
        for (const double e : voidage) lowest = std::isnan(e) ? e : std::min(lowest, e);
        values.push_back(lowest);
    }
    return values;
}

VoidageProfile::VoidageProfile(const mesh::Mesh& mesh, int bins) : cellVolume_(mesh.cellVolumes) {
    double lower = std::numeric_limits<double>::infinity(), upper = -lower;
    for (const auto& p : mesh.points) {
        lower = std::min(lower, p.z());
        upper = std::max(upper, p.z());
    }
    const std::size_t cells = static_cast<std::size_t>(mesh.nCells());
    if (bins <= 0) {
        // The mesh's own resolution: mean z extent of the cells.
        double extent = 0.0;
        for (std::size_t c = 0; c < cells; ++c) {
            double lo = std::numeric_limits<double>::infinity(), hi = -lo;
            for (mesh::Index k = mesh.cellPointOffsets[c]; k < mesh.cellPointOffsets[c + 1]; ++k) {
                const double z = mesh.points[static_cast<std::size_t>(mesh.cellPoints[static_cast<std::size_t>(k)])].z();
                lo = std::min(lo, z);
                hi = std::max(hi, z);
            }
            extent += hi - lo;
        }
        extent /= std::max<std::size_t>(cells, 1);
        bins = extent > 0.0 ? std::max(1, static_cast<int>(std::lround((upper - lower) / extent))) : 1;
    }
    const double width = (upper - lower) / bins;
    std::vector<double> volume(static_cast<std::size_t>(bins), 0.0);
    std::vector<int> slice(cells);
    for (std::size_t c = 0; c < cells; ++c) {
        const int b = width > 0.0 ? std::clamp(static_cast<int>((mesh.cellCentres[c].z() - lower) / width), 0, bins - 1) : 0;
        slice[c] = b;
        volume[static_cast<std::size_t>(b)] += mesh.cellVolumes[c];
    }
    std::vector<int> compact(static_cast<std::size_t>(bins), -1);
    for (int b = 0; b < bins; ++b) {
        if (volume[static_cast<std::size_t>(b)] <= 0.0) continue;
        compact[static_cast<std::size_t>(b)] = static_cast<int>(centres_.size());
        centres_.push_back(lower + (b + 0.5) * width);
        sliceVolume_.push_back(volume[static_cast<std::size_t>(b)]);
    }
    cellSlice_.resize(cells);
    for (std::size_t c = 0; c < cells; ++c) cellSlice_[c] = compact[static_cast<std::size_t>(slice[c])];
}

std::vector<double> VoidageProfile::sample(std::span<const double> voidage) const {
    std::vector<double> sums(centres_.size(), 0.0);
    for (std::size_t c = 0; c < cellSlice_.size(); ++c) sums[static_cast<std::size_t>(cellSlice_[c])] += cellVolume_[c] * voidage[c];
    for (std::size_t b = 0; b < sums.size(); ++b) sums[b] /= sliceVolume_[b];
    return sums;
}

std::vector<std::string> ProbeSampler::csvColumns() const {
    std::vector<std::string> out = columns_;
    for (std::size_t k = 0; k < pressureColumns_.size() && k < out.size(); ++k) out[k] += "_pa";
    return out;
}

} // namespace cgdem::io
