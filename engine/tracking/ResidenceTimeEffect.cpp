// tracking.residence_time (with a [residence_time] section and [particles]): the time each parcel has spent
// with its centre inside a region, accumulated over the DEM sub-steps (the sub-step quadrature of
// ∫ 1_region(x(t)) dt, so a crossing is timed to within one DEM step). A parcel column of the field store:
// it moves with its parcel through sorting and removal, is checkpointed, and written to the .vtp files as
// residence_time [s]; summary.json reports its mean over the parcels present as tracking.mean_residence_time_s.
// The region is an axis-aligned box given by residence_time.region.
#include <optional>
#include <regex>
#include <string>

#include <Eigen/Core>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "engine/graph/ConfigKeys.hpp"
#include "engine/graph/Effect.hpp"
#include "engine/graph/SimulationState.hpp"

namespace cgdem::tracking {
namespace {

using Vec3 = Eigen::Vector3d;
constexpr const char* kSection = "residence_time";
constexpr const char* kEffect = "tracking.residence_time";

struct Box {
    Vec3 lower, upper;
    bool contains(const Vec3& x) const { return (x.array() >= lower.array()).all() && (x.array() <= upper.array()).all(); }
};

std::optional<Box> parseBox(const std::string& text) {
    static const std::string number = R"(([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?))";
    static const std::string point = R"(\[\s*)" + number + R"(\s*,\s*)" + number + R"(\s*,\s*)" + number + R"(\s*\])";
    static const std::regex pattern(R"(\s*box\s*)" + point + R"(\s*)" + point + R"(\s*)");
    std::smatch m;
    if (!std::regex_match(text, m, pattern)) return std::nullopt;
    Box box;
    for (int d = 0; d < 3; ++d) {
        box.lower[d] = std::stod(m[1 + d].str());
        box.upper[d] = std::stod(m[4 + d].str());
        if (!(box.lower[d] < box.upper[d])) return std::nullopt;
    }
    return box;
}

std::optional<std::string> checkRegion(const std::string& text) {
    if (parseBox(text)) return std::nullopt;
    return "expected \"box [x0,y0,z0] [x1,y1,z1]\" with x0 < x1, y0 < y1 and z0 < z1";
}

CGDEM_REGISTER_CONFIG_SECTION(
    config::SectionSchema{kSection, config::SectionKind::Table, false,
                          "Per-parcel residence time in a region (effect tracking.residence_time; needs [particles]).",
                          {config::required(config::key("region", config::ValueType::String, std::nullopt,
                                                        config::textCheck(checkRegion, "box [x0,y0,z0] [x1,y1,z1]"), "m",
                                                        "Axis-aligned box; a parcel's residence_time grows while its centre is inside."))},
                          std::nullopt},
    kEffect);

std::vector<graph::Task> makeTasks(const CaseParams& params, graph::SimulationState& state) {
    const Box box = *parseBox(std::get<std::string>(params.effectSections.at(kSection).at("region")));
    graph::FieldSpec spec;
    spec.name = kEffect;
    spec.owner = kEffect;
    spec.location = graph::Location::Parcel;
    spec.outputName = "residence_time";
    spec.checkpointed = true;
    spec.unit = "s";
    const graph::Field<double> residence = state.fields.declare<double>(spec, 0, 0.0);   // new parcels start at 0
    const graph::Field<Vec3> position = state.fields.field<Vec3>("dem.position");
    state.summaryValues["tracking.mean_residence_time_s"] = [residence] {
        const auto& t = residence.values();
        double sum = 0.0;
        for (const double value : t) sum += value;
        return t.empty() ? 0.0 : sum / static_cast<double>(t.size());
    };
    graph::Task task;
    task.name = kEffect;
    // After the sub-step's drift and the neighbour pass, which may sort the parcels (dem.parcel_order).
    task.reads = {"dem.position", "dem.parcel_order"};
    task.writes = {kEffect};
    task.body = [residence, position, box](const graph::StepContext& context) {
        const auto x = position.read();
        const auto t = residence.write();
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, x.size(), 4096), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t i = r.begin(); i < r.end(); ++i)
                if (box.contains(x[i])) t[i] += context.dt;
        });
    };
    return {task};
}

} // namespace

CGDEM_REGISTER_EFFECT(graph::Effect{kEffect, graph::Phase::DemSubstep,
                                    "residence time of each parcel in the [residence_time] region, written to the .vtp",
                                    [](const CaseParams& p) { return p.particles && p.effectSections.count(kSection) > 0; },
                                    makeTasks});

} // namespace cgdem::tracking
