#pragma once
// Piecewise power-law EMMS correction: H_d = A (Re_i + B)^C / s with A, B, C cubic polynomials in ε, one
// set per voidage band (Wang & Li 2007; Lu, Wang & Li 2009; Zhang et al. 2010). Outside every band H_d = 1.
#include <vector>

#include "engine/coupling/EmmsCorrection.hpp"

namespace cgdem::coupling {

class PowerLawBands : public EmmsCorrection {
public:
    PowerLawBands() = default;
    PowerLawBands(std::vector<EmmsBandParams> bands, double scale) : bands_(std::move(bands)), scale_(scale) {}
    std::string name() const override { return "table"; }
    // [[coupling.emms_band]] + emms_scale (when emms_file is not given).
    void configure(const CouplingParams& params, const std::filesystem::path& caseDir) override;
    double raw(double voidage, double interstitialReynolds) const override;

protected:
    std::vector<EmmsBandParams> bands_;
    double scale_ = 1.0;
};

// Zhang, Lu, Wang & Li (2010), Chem. Eng. J. 162:821, Table 1 (CFB, d = 0.2 mm, ρ_p = 2000), s = 1.376.
PowerLawBands zhang2010Bands();

} // namespace cgdem::coupling
