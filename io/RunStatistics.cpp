#include "io/RunStatistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "engine/graph/CheckpointStream.hpp"

namespace cgdem::io {

namespace ck = graph::checkpoint;

RunStatistics::RunStatistics(std::vector<std::string> columns, double windowStart_s, std::size_t profileSlices)
    : columns_(std::move(columns)), windowStart_(windowStart_s), mean_(columns_.size(), 0.0),
      sumSquares_(columns_.size(), 0.0), profileMean_(profileSlices, 0.0),
      minVoidage_(std::numeric_limits<double>::infinity()) {}

bool RunStatistics::inWindow(double time_s) const {
    // Sample times are step counts times dt; allow their round-off at the window's edge.
    return time_s >= windowStart_ * (1.0 - 1e-12) - 1e-15;
}

void RunStatistics::add(double time_s, std::span<const double> values, std::span<const double> profile) {
    if (values.size() != columns_.size()) throw std::invalid_argument("RunStatistics::add: wrong number of values");
    for (std::size_t c = 0; c < values.size(); ++c) {
        if (std::isnan(values[c])) sawNan_ = true;
        if (columns_[c] == "min_voidage") minVoidage_ = std::min(minVoidage_, values[c]);
    }
    if (!inWindow(time_s)) return;
    ++samples_;
    lastTime_ = time_s;
    const double n = static_cast<double>(samples_);
    for (std::size_t c = 0; c < values.size(); ++c) {
        const double delta = values[c] - mean_[c];
        mean_[c] += delta / n;
        sumSquares_[c] += delta * (values[c] - mean_[c]);
    }
    if (!profile.empty()) {
        if (profile.size() != profileMean_.size()) throw std::invalid_argument("RunStatistics::add: wrong profile size");
        for (std::size_t b = 0; b < profile.size(); ++b) profileMean_[b] += (profile[b] - profileMean_[b]) / n;
    }
}

double RunStatistics::rms(std::size_t column) const {
    return samples_ > 0 ? std::sqrt(std::max(0.0, sumSquares_[column]) / static_cast<double>(samples_)) : 0.0;
}

void RunStatistics::writeTo(SummaryJson& summary, const std::vector<std::string>& pressureColumns,
                            const std::vector<double>& profileZ) const {
    if (std::any_of(columns_.begin(), columns_.end(), [](const std::string& c) { return c == "min_voidage"; }))
        summary.set("health.min_voidage", minVoidage_);
    summary.set("health.nan", sawNan_);
    if (samples_ == 0) return;
    summary.set("statistics.samples", samples_);
    summary.set("statistics.window_s", nlohmann::json::array({windowStart_, lastTime_}));
    for (std::size_t c = 0; c < columns_.size(); ++c) {
        const std::string& name = columns_[c];
        if (name == "bed_height_m") {
            summary.set("bed.mean_height_m", mean_[c]);
            summary.set("bed.rms_height_m", rms(c));
            summary.set("bed.window_s", nlohmann::json::array({windowStart_, lastTime_}));
        } else if (std::find(pressureColumns.begin(), pressureColumns.end(), name) != pressureColumns.end()) {
            summary.set({"pressure", name, "mean_pa"}, mean_[c]);
            summary.set({"pressure", name, "std_pa"}, rms(c));
        } else if (name == "kinetic_energy_j") {
            summary.set("bed.kinetic_energy_mean_j", mean_[c]);
        }
    }
    if (!profileMean_.empty()) {
        summary.set("voidage_profile.z_m", profileZ);
        summary.set("voidage_profile.voidage", profileMean_);
    }
}

void RunStatistics::save(std::ostream& out) const {
    ck::write<std::int64_t>(out, samples_);
    ck::write(out, lastTime_);
    ck::writeVector(out, mean_);
    ck::writeVector(out, sumSquares_);
    ck::writeVector(out, profileMean_);
    ck::write(out, minVoidage_);
    ck::write<std::uint8_t>(out, sawNan_ ? 1 : 0);
}

void RunStatistics::load(std::istream& in) {
    samples_ = static_cast<long>(ck::read<std::int64_t>(in));
    lastTime_ = ck::read<double>(in);
    auto mean = ck::readVector<double>(in), squares = ck::readVector<double>(in), profile = ck::readVector<double>(in);
    if (mean.size() != mean_.size() || squares.size() != sumSquares_.size() || profile.size() != profileMean_.size())
        throw std::runtime_error("the probe columns or profile slices differ from this case's");
    mean_ = std::move(mean);
    sumSquares_ = std::move(squares);
    profileMean_ = std::move(profile);
    minVoidage_ = ck::read<double>(in);
    sawNan_ = ck::read<std::uint8_t>(in) != 0;
}

} // namespace cgdem::io
