#include "io/RunResults.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "engine/coupling/FluidizationVelocities.hpp"
#include "io/Probes.hpp"

namespace cgdem::io {

namespace {

double norm(const Vector3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// The probes.csv columns by header name, rows in file order.
std::map<std::string, std::vector<double>> readColumns(const std::filesystem::path& path) {
    std::map<std::string, std::vector<double>> columns;
    std::ifstream in(path);
    std::string line;
    if (!std::getline(in, line)) return columns;
    std::vector<std::string> names;
    for (std::stringstream header(line); std::getline(header, line, ',');) names.push_back(line);
    while (std::getline(in, line)) {
        std::stringstream fields(line);
        std::string field;
        for (std::size_t k = 0; k < names.size() && std::getline(fields, field, ','); ++k)
            columns[names[k]].push_back(std::strtod(field.c_str(), nullptr));
    }
    return columns;
}

nlohmann::json statisticsJson(const SampleStatistics& s, const char* unit) {
    nlohmann::json j;
    j[std::string("mean_") + unit] = s.mean;
    j[std::string("standard_error_") + unit] = s.standardError ? nlohmann::json(*s.standardError) : nlohmann::json(nullptr);
    j[std::string("std_") + unit] = s.standardDeviation;
    return j;
}

std::string plusMinus(const nlohmann::json& j, const std::string& unit, double scale, const char* format) {
    std::string text = fmt::format(fmt::runtime(format), j.at("mean_" + unit).get<double>() * scale);
    const auto& se = j.at("standard_error_" + unit);
    text += se.is_null() ? " ± n/a (too few samples)" : fmt::format(fmt::runtime(std::string(" ± ") + format), se.get<double>() * scale);
    return text;
}

} // namespace

SampleStatistics batchMeanStatistics(const std::vector<double>& samples, int batches) {
    SampleStatistics s;
    s.samples = static_cast<long>(samples.size());
    if (samples.empty()) return s;
    double sum = 0.0;
    for (double x : samples) sum += x;
    s.mean = sum / static_cast<double>(samples.size());
    double squares = 0.0;
    for (double x : samples) squares += (x - s.mean) * (x - s.mean);
    s.standardDeviation = std::sqrt(squares / static_cast<double>(samples.size()));
    if (batches < 2 || s.samples < 2L * batches) return s;
    // Equal batches over the last batches * size samples (the few left over are the window's first).
    const long size = s.samples / batches, first = s.samples - size * batches;
    std::vector<double> means(static_cast<std::size_t>(batches), 0.0);
    for (int b = 0; b < batches; ++b) {
        for (long k = 0; k < size; ++k) means[b] += samples[static_cast<std::size_t>(first + b * size + k)];
        means[b] /= static_cast<double>(size);
    }
    double meanOfMeans = 0.0;
    for (double m : means) meanOfMeans += m;
    meanOfMeans /= batches;
    double spread = 0.0;
    for (double m : means) spread += (m - meanOfMeans) * (m - meanOfMeans);
    s.standardError = std::sqrt(spread / (batches - 1) / batches);
    return s;
}

double distributorArea(const mesh::Mesh& mesh, const CaseParams& params) {
    double inlet = 0.0;
    for (const BoundaryParams& b : params.boundaries)
        if (b.type == BoundaryType::VelocityInlet || b.type == BoundaryType::MassFlowInlet)
            if (const int patch = mesh.findPatch(b.name); patch >= 0) inlet += mesh.patchArea(patch);
    if (inlet > 0.0) return inlet;
    double downward = 0.0;
    for (mesh::Index f = mesh.nInternalFaces; f < mesh.nFaces(); ++f) downward += std::max(0.0, -mesh.faceAreas[f].z());
    return downward;
}

double superficialInletVelocity(const mesh::Mesh& mesh, const CaseParams& params) {
    double flow = 0.0, area = 0.0;   // volumetric inflow [m3/s] and inlet area [m2]
    for (const BoundaryParams& b : params.boundaries) {
        const int patch = mesh.findPatch(b.name);
        if (patch < 0) continue;
        const double patchArea = mesh.patchArea(patch);
        if (b.type == BoundaryType::VelocityInlet) {
            const double speed = b.normalVelocity ? *b.normalVelocity : (b.velocity ? norm(*b.velocity) : 0.0);
            flow += speed * patchArea;
            area += patchArea;
        } else if (b.type == BoundaryType::MassFlowInlet && b.massFlow && params.gas) {
            flow += *b.massFlow / params.gas->density;
            area += patchArea;
        }
    }
    return area > 0.0 ? flow / area : 0.0;
}

nlohmann::json runResults(const CaseParams& params, const mesh::Mesh& mesh, const graph::SimulationState& state,
                          const SummaryJson& summary, const std::filesystem::path& probesCsv,
                          const std::vector<std::string>& warnings) {
    nlohmann::json results = nlohmann::json::object();
    const double g = norm(params.gravity);
    const auto columns = readColumns(probesCsv);
    const auto times = columns.count("time_s") ? columns.at("time_s") : std::vector<double>{};
    const double from = params.output.statisticsFrom;
    auto windowed = [&](const std::string& name) {
        std::vector<double> values;
        const auto found = columns.find(name);
        if (found == columns.end()) return values;
        for (std::size_t k = 0; k < times.size() && k < found->second.size(); ++k)
            if (times[k] >= from * (1.0 - 1e-12) - 1e-15) values.push_back(found->second[k]);
        return values;
    };
    results["window_s"] = {from, times.empty() ? 0.0 : times.back()};
    results["samples"] = static_cast<long>(windowed("time_s").size());

    // The bed: the parcels in the domain at the end.
    double solidsMass = 0.0;
    long parcels = 0;
    if (const auto* mass = findField(state.parcelFields, "mass"); mass && mass->real) {
        for (double m : mass->real()) solidsMass += m;
        parcels = static_cast<long>(mass->real().size());
    }
    const double area = distributorArea(mesh, params);
    const double weightPerArea = area > 0.0 ? solidsMass * g / area : 0.0;
    if (params.particles) {
        results["bed"]["solids_mass_kg"] = solidsMass;
        results["bed"]["distributor_area_m2"] = area;
        results["bed"]["weight_per_area_pa"] = weightPerArea;
    }

    const double gasDensity = params.gas ? params.gas->density : 0.0;
    for (const PressureDropParams& drop : params.output.pressureDrops) {
        const SampleStatistics s = batchMeanStatistics(windowed(drop.name + "_pa"));
        if (s.samples == 0) continue;
        nlohmann::json j = statisticsJson(s, "pa");
        j["samples"] = s.samples;
        double lower = 0.0, upper = 0.0;
        for (const ProbeParams& probe : params.output.probes) {
            if (probe.name == drop.from) lower = probe.point[2];
            if (probe.name == drop.to) upper = probe.point[2];
        }
        if (params.particles) {
            j["weight_per_area_pa"] = weightPerArea;
            if (upper > lower && params.gas) {
                const double head = gasDensity * g * (upper - lower);
                j["gas_head_pa"] = head;
                j["weight_per_area_plus_head_pa"] = weightPerArea + head;
                j["mean_over_expected"] = s.mean / (weightPerArea + head);
            } else if (weightPerArea > 0.0) {
                j["mean_over_expected"] = s.mean / weightPerArea;
            }
        }
        results["pressure_drops"][drop.name] = j;
    }

    // Every tap too, in summary.json only: the study's noise level of each pressure quantity.
    for (const ProbeParams& probe : params.output.probes) {
        const SampleStatistics s = batchMeanStatistics(windowed(probe.name + "_pa"));
        if (s.samples > 0) results["pressure_taps"][probe.name] = statisticsJson(s, "pa");
    }

    if (const auto heights = windowed("bed_height_m"); !heights.empty()) {
        const SampleStatistics h = batchMeanStatistics(heights);
        nlohmann::json j = statisticsJson(h, "m");
        j["rms_m"] = h.standardDeviation;
        j.erase("std_m");
        results["bed"]["height"] = j;
        if (params.particles && area > 0.0 && h.mean > 0.0)
            results["bed"]["voidage"] = 1.0 - solidsMass / params.particles->density / (area * h.mean);
    }

    if (params.particles && params.gas) {
        const coupling::FluidizationInputs in{params.particles->diameter, params.particles->density, params.gas->density,
                                               params.gas->viscosity, g};
        const double umf = coupling::minimumFluidizationVelocityWenYu(in);
        const double inflow = superficialInletVelocity(mesh, params);
        results["fluidization"] = {{"superficial_velocity_m_s", inflow},
                                   {"u_mf_wen_yu_m_s", umf},
                                   {"u_over_u_mf", inflow / umf},
                                   {"terminal_velocity_m_s", coupling::terminalVelocitySchillerNaumann(in)}};
    }
    if (params.particles) {
        auto count = [&](const char* key) { return summary.contains(key) ? summary.at(key).get<long long>() : 0LL; };
        results["parcels"] = {{"in_domain", parcels},
                              {"inserted", count("conservation.parcels_inserted")},
                              {"exited", count("conservation.parcels_exited")},
                              {"lost", count("conservation.parcels_lost")}};
    }
    if (summary.contains("conservation.gas_mass_imbalance_rel"))
        results["gas_mass_imbalance_rel"] = summary.at("conservation.gas_mass_imbalance_rel");
    results["warnings"] = warnings;
    return results;
}

std::string formatRunResults(const nlohmann::json& r) {
    const double from = r.at("window_s")[0].get<double>(), to = r.at("window_s")[1].get<double>();
    std::string out = r.at("samples").get<long>() > 0
                          ? fmt::format("results over {:.6g}-{:.6g} s ({} samples)\n", from, to, r.at("samples").get<long>())
                          : fmt::format("results (no statistics: the window starts at {:.6g} s, after the last sample at {:.6g} s)\n",
                                        from, to);
    if (r.contains("pressure_drops")) {
        for (const auto& [name, d] : r.at("pressure_drops").items()) {
            out += fmt::format("  pressure drop {}: {} Pa (std {:.4g} Pa)", name, plusMinus(d, "pa", 1.0, "{:.4g}"),
                               d.at("std_pa").get<double>());
            if (d.contains("weight_per_area_plus_head_pa") && d.contains("mean_over_expected"))
                out += fmt::format("; W/A {:.4g} Pa, W/A + gas head {:.4g} Pa: ratio {:.3f}", d.at("weight_per_area_pa").get<double>(),
                                   d.at("weight_per_area_plus_head_pa").get<double>(), d.at("mean_over_expected").get<double>());
            else if (d.contains("mean_over_expected") && d.contains("weight_per_area_pa"))
                out += fmt::format("; W/A {:.4g} Pa: ratio {:.3f}", d.at("weight_per_area_pa").get<double>(),
                                   d.at("mean_over_expected").get<double>());
            out += "\n";
        }
    }
    if (r.contains("bed") && r.at("bed").contains("height")) {
        const auto& h = r.at("bed").at("height");
        out += fmt::format("  bed height h_p {} mm (RMS {:.3g} mm)", plusMinus(h, "m", 1e3, "{:.4g}"), h.at("rms_m").get<double>() * 1e3);
        if (r.at("bed").contains("voidage")) out += fmt::format(", bed voidage {:.3f}", r.at("bed").at("voidage").get<double>());
        out += "\n";
    }
    if (r.contains("bed") && r.at("bed").contains("solids_mass_kg"))
        out += fmt::format("  bed mass {:.4g} kg over {:.4g} m2: W/A {:.4g} Pa\n", r.at("bed").at("solids_mass_kg").get<double>(),
                           r.at("bed").at("distributor_area_m2").get<double>(), r.at("bed").at("weight_per_area_pa").get<double>());
    if (r.contains("fluidization")) {
        const auto& f = r.at("fluidization");
        out += fmt::format("  U/U_mf {:.3g}: U {:.4g} m/s, U_mf {:.4g} m/s (Wen & Yu), terminal velocity {:.4g} m/s\n",
                           f.at("u_over_u_mf").get<double>(), f.at("superficial_velocity_m_s").get<double>(),
                           f.at("u_mf_wen_yu_m_s").get<double>(), f.at("terminal_velocity_m_s").get<double>());
    }
    if (r.contains("parcels")) {
        const auto& p = r.at("parcels");
        out += fmt::format("  parcels: {} inserted, {} in the domain, {} exited, {} lost\n", p.at("inserted").get<long long>(),
                           p.at("in_domain").get<long>(), p.at("exited").get<long long>(), p.at("lost").get<long long>());
    }
    if (r.contains("gas_mass_imbalance_rel"))
        out += fmt::format("  gas mass imbalance: {:.3g} of the step's flux at worst\n", r.at("gas_mass_imbalance_rel").get<double>());
    const auto& warnings = r.at("warnings");
    if (warnings.empty()) out += "  warnings: none\n";
    for (const auto& w : warnings) out += "  warning: " + w.get<std::string>() + "\n";
    return out;
}

} // namespace cgdem::io
