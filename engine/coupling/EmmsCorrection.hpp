#pragma once
// The EMMS drag-correction family (drag_correction/*, Jurtz et al. 2020, Sec. 2.2): a model maps
// the local voidage and the slip Reynolds number to the heterogeneity index H_d = β_EMMS / β, which
// multiplies the base drag law. Re here is the interstitial slip Reynolds number Re_i = ρ_g d0 |u − v| / μ
// (the drag laws' Re carries an extra ε). Where a correlation is not defined H_d = 1. The value
// used is always clipped to [kMinimumCorrection, 1] (H_d only lowers the drag; the floor keeps a fit
// that crosses zero from switching the drag off).
#include <filesystem>
#include <memory>
#include <string>

#include "engine/dem/ModelRegistry.hpp"
#include "engine/graph/CaseParams.hpp"

namespace cgdem::coupling {

inline constexpr double kMinimumCorrection = 1e-3;

class EmmsCorrection {
public:
    static std::string family() { return "drag_correction"; }
    virtual ~EmmsCorrection() = default;
    virtual std::string name() const = 0;
    // Reads what the model needs from [coupling] (bands, table file); `caseDir` resolves relative paths.
    // InputError naming the key on bad input.
    virtual void configure(const CouplingParams&, const std::filesystem::path& /*caseDir*/) {}
    // The correlation's own value (not clipped).
    virtual double raw(double voidage, double interstitialReynolds) const = 0;
    // H_d as used: raw value clipped to [kMinimumCorrection, 1].
    double correction(double voidage, double interstitialReynolds) const;
};

using EmmsRegistry = dem::ModelRegistry<EmmsCorrection>;

// The configured correction named by coupling.drag_correction (not "none").
std::unique_ptr<EmmsCorrection> makeEmmsCorrection(const CouplingParams& params, const std::filesystem::path& caseDir);

// The H_d actually used over a grid of voidages and interstitial Reynolds numbers, as CSV:
// a header "voidage,Re=<r1>,Re=<r2>,..." then one row per voidage (for the output folder).
std::string correctionTableCsv(const EmmsCorrection& correction);

} // namespace cgdem::coupling
