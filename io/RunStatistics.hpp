#pragma once
// Time-averaged statistics of the probe columns over the window [statistics_from, end] (Jurtz et al. 2020):
// the mean of N samples (Eq. 8, <h> = sum h_k / N) and the RMS of the fluctuation about it
// (Eq. 9, sqrt(sum (h_k - <h>)^2 / N)), which for the pressures is reported as their standard deviation
// (the same population formula, 1/N). Accumulated with Welford's update, in sample order, so the result
// does not depend on threads, and saved in checkpoints so a restarted run ends with the same bits.
// Also the time-averaged axial voidage profile (mean of the per-sample profiles) and the run-long
// minimum voidage and NaN flag for "health".
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "io/SummaryJson.hpp"

namespace cgdem::io {

class RunStatistics {
public:
    RunStatistics(std::vector<std::string> columns, double windowStart_s, std::size_t profileSlices);

    // One sample of every column (in columns' order) at time_s; the profile may be empty (no voidage).
    // Only samples at or after the window start enter the means; every sample enters health.
    void add(double time_s, std::span<const double> values, std::span<const double> profile);
    bool inWindow(double time_s) const;

    long samples() const { return samples_; }
    double mean(std::size_t column) const { return mean_[column]; }
    // sqrt(sum (x - mean)^2 / N): Eq. 9 for h_p, the standard deviation for the pressures.
    double rms(std::size_t column) const;
    const std::vector<double>& profileMean() const { return profileMean_; }
    double windowEnd() const { return lastTime_; }

    // Fills bed.*, pressure.<name>.*, voidage_profile.* and health.min_voidage / health.nan with what the
    // columns provide: bed from "bed_height_m", pressures from `pressureColumns`, the profile at `profileZ`.
    void writeTo(SummaryJson& summary, const std::vector<std::string>& pressureColumns,
                 const std::vector<double>& profileZ) const;

    void save(std::ostream& out) const;
    void load(std::istream& in);

private:
    std::vector<std::string> columns_;
    double windowStart_;
    long samples_ = 0;
    double lastTime_ = 0.0;
    std::vector<double> mean_, sumSquares_;   // Welford's M1 and M2 per column
    std::vector<double> profileMean_;
    double minVoidage_;
    bool sawNan_ = false;
};

} // namespace cgdem::io
