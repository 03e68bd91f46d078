#pragma once
// Courant numbers of the gas step, the figure a user sets gas.dt by. Cell form, OpenFOAM's definition in
// volume-averaged form: Co_c = Δt Σ_f |φ_f| / (2 ε_c V_c), φ the superficial face fluxes ε_f u_f · S_f, so
// that Co_c is the interstitial speed times Δt over the cell's length through which the gas moves (u Δt / h
// for a cube). Inlet form, for the start-up check before any flow has developed: the superficial inflow
// speed times Δt over the mesh's mean cell size (V / N)^(1/3), the scale on which the bed's flow is resolved
// (a thin boundary layer of cells at the inlet does not make a step wrong: the hard-case suite runs one).
#include <span>

#include "engine/gas/CellFields.hpp"
#include "engine/gas/GasBoundary.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::gas {

// The limits a run holds the gas step to, set where the answer of the cylinder bed moves (cases/cylinder/
// README.md, "The gas step": gas.dt from 2.5e-4 to 1e-2 s, 0.6 s of statistics each). Up to a cell number of
// 2.2 the bed height, its RMS and the pressure drop stay within their standard errors of the finest step's;
// at 2.8 the RMS of h is 57 % above (about 2.5 standard errors): a run warns above 2.5. A large local
// number alone is no proof of a wrong answer (the hard-case suite runs thin prism layers at 40 and a fine
// powder at 6 and meets its own checks), so the run goes on and says so. The inlet number (the superficial
// inflow's travel per step over the mean cell size) refuses a step at start-up above 1, unless gas.force_dt:
// the cylinder's bed is 30 % too tall at 0.83 already, and the bubbling bed runs its cells at 6 to 8 times
// the inlet number.
inline constexpr double kInletCourantLimit = 1.0;
inline constexpr double kCourantWarning = 2.5;

struct CourantMaximum {
    double value = 0.0;
    mesh::Index cell = -1;   // where it is reached; -1 for a mesh without flow
};

// Over all cells; `flux` has one entry per face (internal, then boundary), `voidage` one per cell.
CourantMaximum maxCourantNumber(const mesh::Mesh& mesh, std::span<const double> flux, const ScalarField& voidage,
                                double dt);

// Over the faces of velocity and mass-flow inlets carrying inflow; `cell` is the cell behind the fastest face.
CourantMaximum maxInletCourantNumber(const mesh::Mesh& mesh, const GasBoundary& boundary, std::span<const double> flux,
                                     double dt);

} // namespace cgdem::gas
