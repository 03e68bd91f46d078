#pragma once
// The drag family (drag/*, Model A; each law's file cites its paper): a law gives the interphase momentum exchange
// coefficient of a homogeneous suspension, β [kg/(m³ s)], evaluated at the primary diameter d0, the
// local voidage ε and the slip Reynolds number Re = ε ρ_g d0 |u − v| / μ. Laws return β/φ (the
// coefficient per unit solids fraction), which stays finite for a single particle (φ → 0) and for Re → 0,
// so that every law can be evaluated at rest and in a dilute cell. The force on one parcel of scale
// factor l is f_d = W V0 (β/φ) (u − v) with W = l³ (default; MFiX drag_gp_des.f, CFDEM scaleDia) or the
// l², l options of DragScaling. Laws are pure functions of their inputs.
#include <memory>
#include <string>

#include "engine/dem/ModelRegistry.hpp"

namespace cgdem::coupling {

struct DragInput {
    double voidage = 1.0;     // ε, in (0, 1]
    double reynolds = 0.0;    // Re = ε ρ_g d0 |u − v| / μ ≥ 0
    double viscosity = 0.0;   // μ [Pa s]
    double diameter = 0.0;    // d0 [m]
};

class DragLaw {
public:
    static std::string family() { return "drag"; }
    virtual ~DragLaw() = default;
    virtual std::string name() const = 0;
    // β/φ [kg/(m³ s)], finite for φ → 0 and Re → 0.
    virtual double betaPerSolids(const DragInput& in) const = 0;
    // β = φ (β/φ) [kg/(m³ s)].
    double beta(const DragInput& in) const { return (1.0 - in.voidage) * betaPerSolids(in); }
};

using DragLawRegistry = dem::ModelRegistry<DragLaw>;

// The law named in the config (`key` names the entry for the error message).
std::unique_ptr<DragLaw> makeDragLaw(const std::string& name, const std::string& key = "coupling.drag");

// How the drag of one primary particle scales to a parcel of scale factor l: W = l³ (the parcel stands for
// l³ particles, Jurtz Eq. 6), l² or l (options found in the literature for calibrated coarse graining).
enum class DragScaling { Cubic, Square, Linear };
double dragWeight(DragScaling scaling, double scaleFactor);

// Schiller–Naumann C_d Re = 24 (1 + 0.15 Re^0.687) for Re ≤ 1000, 0.44 Re above: finite as Re → 0.
double schillerNaumannCdRe(double reynolds);

// Pieces shared by laws that combine others (Gidaspow uses Ergun and Wen–Yu).
double ergunBetaPerSolids(const DragInput& in);
double wenYuBetaPerSolids(const DragInput& in);

} // namespace cgdem::coupling
