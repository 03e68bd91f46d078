#pragma once
// The realizable k–epsilon model of Shih, Liou, Shabbir, Yang & Zhu (1995, Computers & Fluids 24:227) in
// the volume-averaged form of the gas (voidage eps weighting as in the momentum equation):
//   d(eps rho k)/dt + div(eps rho u k) = div(eps (mu + mu_t / sigma_k) grad k) + eps (G_k - rho e)
//   d(eps rho e)/dt + div(eps rho u e) = div(eps (mu + mu_t / sigma_e) grad e)
//                                        + eps (rho C1 S e - rho C2 e^2 / (k + sqrt(nu e)))
// with e the dissipation rate, S = sqrt(2 S_ij S_ij), G_k = mu_t S^2, C1 = max(0.43, eta / (eta + 5)),
// eta = S k / e, C2 = 1.9, sigma_k = 1, sigma_e = 1.2, and mu_t = rho Cmu k^2 / e with the variable
//   Cmu = 1 / (A0 + As k U* / e),  U* = sqrt(S_ij S_ij + W_ij W_ij),  A0 = 4.04,  As = sqrt(6) cos(phi),
//   phi = arccos(sqrt(6) W) / 3,  W = S_ij S_jk S_ki / (S_ij S_ij)^(3/2)
// (W_ij the rotation tensor in the inertial frame). The isotropic part 2/3 rho k of the Reynolds stress
// is absorbed in the pressure, and the viscous stress keeps the Laplacian form of the laminar solver
// (mu + mu_t) grad u; the transpose part div(mu_t grad u^T) vanishes for a fully developed shear flow.
//
// Discretisation, chosen so that k and e stay positive on any mesh: implicit Euler in time on the
// convective form (the conservative form minus the field times the discrete continuity equation, the
// bounded form of OpenFOAM's "bounded Gauss"), first-order upwind convection, orthogonal-part diffusion
// only (a deferred non-orthogonal correction is an explicit source of either sign on tetrahedra),
// productions explicit (G_k limited to 10 rho e, Menter 1994) and sinks implicit. Every off-diagonal is
// then <= 0 and the diagonal dominates, so the solution of a positive right-hand side is positive; k and
// e are floored anyway, and the cells where a floor acted are counted. Wall-adjacent cells take standard
// wall functions (WallFunctions.hpp): fixed e, the wall-function production of k, the equilibrium
// Cmu = 0.09 in mu_t, and the wall viscosity mu_w on the wall faces of the momentum equation. Inlets take
// k = 3/2 (I |u_b|)^2 and e = Cmu^(3/4) k^(3/2) / l from the turbulence intensity I and length scale l;
// outlets are zero-gradient (backflow takes the inlet formula).
#include <iosfwd>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "engine/gas/CellMatrix.hpp"
#include "engine/gas/FaceDeltas.hpp"
#include "engine/gas/GasBoundary.hpp"
#include "engine/gas/GasSettings.hpp"
#include "engine/gas/GasState.hpp"

namespace cgdem::gas {

namespace realizable {
inline constexpr double kA0 = 4.04;
inline constexpr double kC2 = 1.9;
inline constexpr double kSigmaK = 1.0;
inline constexpr double kSigmaDissipation = 1.2;

// Cmu of Shih et al. (1995) for the velocity gradient G_ij = du_i/dx_j [1/s], k [m2/s2], e [m2/s3].
double cmu(const Eigen::Matrix3d& velocityGradient, double k, double dissipation);
// C1 = max(0.43, eta / (eta + 5)) for eta = S k / e.
double c1(double eta);
// S = sqrt(2 S_ij S_ij) [1/s].
double strainRate(const Eigen::Matrix3d& velocityGradient);
} // namespace realizable

struct TurbulenceStepReport {
    int kIterations = 0, dissipationIterations = 0;   // BiCGSTAB iterations
    long clippedK = 0, clippedDissipation = 0;        // cells where the floor acted
    long cappedViscosity = 0;                         // cells where mu_t reached kMaxViscosityRatio mu
    bool converged = true;
};

// Cell and face fields of the model (structs of arrays; allocated only when a scene asks for turbulence).
struct TurbulenceFields {
    ScalarField k;                      // turbulent kinetic energy [m2/s2]
    ScalarField dissipation;            // its dissipation rate e [m2/s3]
    ScalarField turbulentViscosity;     // mu_t [Pa s]
    std::vector<double> faceViscosity;  // mu + mu_t on every face, mu_w of the wall function on walls [Pa s]
};

class RealizableKEpsilon {
public:
    static constexpr double kMinK = 1e-12;             // floor of k [m2/s2]
    static constexpr double kMinDissipation = 1e-15;   // floor of e [m2/s3]
    // Upper bound of mu_t / mu: a guard against a transient blow-up of k / e on a bad cell (the developed
    // channel at Re = 1e5 reaches a few hundred).
    static constexpr double kMaxViscosityRatio = 1e5;
    static constexpr double kProductionLimit = 10.0;   // G_k <= 10 rho e (Menter 1994)

    RealizableKEpsilon(const mesh::Mesh& mesh, std::shared_ptr<const MatrixPattern> pattern, const GasSettings& settings,
                       const GasBoundary& boundary);

    // Uniform k and e from the intensity and length scale at the mean inlet speed (the boundary
    // velocities of `gas`), mu_t with the equilibrium Cmu = 0.09.
    void initialise(const FaceDeltas& deltas, const GasState& gas);

    // One segregated step after the gas step: e, then k, then mu_t and the face viscosities. `gas` holds
    // the end-of-step velocity and fluxes and eps^{n+1} (voidage) and eps^n (voidageOldOld after the gas
    // step's shift of time levels); velocityGradients[i](c, j) = du_i/dx_j in cell c.
    TurbulenceStepReport advance(double dt, const FaceDeltas& deltas, const GasState& gas,
                                 const VectorField (&velocityGradients)[3]);

    const TurbulenceFields& fields() const { return fields_; }
    void saveCheckpoint(std::ostream& out) const;
    void loadCheckpoint(std::istream& in);
    std::size_t memoryBytes() const;

private:
    double inletK(double speed) const;
    double inletDissipation(double k) const;
    // mu_t in every cell (Cmu from the gradients, or 0.09 without) and the face viscosities.
    long updateViscosity(const FaceDeltas& deltas, const VectorField (*velocityGradients)[3]);
    enum class Equation { K, Dissipation };
    void assemble(Equation equation, double dt, const FaceDeltas& deltas, const GasState& gas, const ScalarField& old,
                  const ScalarField& implicitRate, const ScalarField& explicitSource, ScalarField& rhs);

    const mesh::Mesh& mesh_;
    GasSettings settings_;
    const GasBoundary& boundary_;
    std::vector<char> wallFaces_;      // per boundary face: a no-slip wall
    std::vector<mesh::Index> wallCells_;   // cells with at least one wall face
    std::vector<char> wallCell_;           // per cell: 1 for the cells of wallCells_
    CellMatrix matrix_;
    TurbulenceFields fields_;
};

} // namespace cgdem::gas
