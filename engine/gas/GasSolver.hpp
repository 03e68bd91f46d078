#pragma once
// One gas time step of the volume-averaged incompressible equations, Model A (Zhou et al. 2010, set II):
//   V (eps^{n+1} - eps^n)/dt + sum_f F_f = 0,                 F_f = eps_f u_f . S_f
//   rho [d(eps u)/dt + div(eps u u)] = -eps grad p + div(eps mu grad u) + eps rho g - K u + S
// on collocated cells: implicit Euler or BDF2, upwind or van Leer convection with deferred correction,
// over-relaxed non-orthogonal diffusion, PISO pressure correction (Issa 1986) with Rhie-Chow face fluxes
// weighted by eps and the transient correction of the face flux (OpenFOAM's ddtCorr), and SIMPLE-style
// outer iterations with relaxation as an option. Gravity is absorbed in p_rgh = p - rho g . x.
#include <functional>
#include <iosfwd>
#include <memory>

#include "engine/gas/CellMatrix.hpp"
#include "engine/gas/FaceDeltas.hpp"
#include "engine/gas/FluxReconstruction.hpp"
#include "engine/gas/GasBoundary.hpp"
#include "engine/gas/GasSettings.hpp"
#include "engine/gas/GasState.hpp"
#include "engine/gas/LeastSquaresGradient.hpp"
#include "engine/gas/RealizableKEpsilon.hpp"
#include "mesh/CellClusters.hpp"

namespace cgdem::gas {

struct GasStepReport {
    int pressureIterations = 0;      // CG iterations summed over all pressure solves of the step
    int pressureSolves = 0;
    int momentumIterations = 0;      // BiCGSTAB iterations summed over components and outer iterations
    double momentumResidual = 0.0;   // initial residual of the first momentum solve (x component)
    double pressureResidual = 0.0;   // initial residual of the last pressure solve
    double pressureFinalResidual = 0.0;
    bool converged = true;           // every linear solve reached its tolerance
    // Largest momentum diagonal over its time and exchange terms (ρ ε V / Δt + K V) in the step's last
    // outer iteration, and its cell: a Courant and diffusion number (GasSettings.hpp, kHighMomentumDominance).
    double momentumDominance = 1.0;
    long dominantCell = 0;
    // Flux scale: boundary flux + V |d(eps)/dt| + 1e-5 V_domain / dt (GasSolver::advance) [m3/s].
    double continuityGlobal = 0.0;   // |sum over cells of the mass imbalance| / flux scale
    double continuityLocal = 0.0;    // sum over cells of |imbalance| / flux scale
};

class GasSolver {
public:
    // The fields (GasState, the pressure gradient) are declared in `store`, a run's SimulationState::fields;
    // without one the solver owns a store of its own (tests, tools).
    GasSolver(std::shared_ptr<const mesh::Mesh> mesh, GasSettings settings, GasBoundary boundary,
              graph::FieldStore* store = nullptr);
    // The gradient operators refer to the solver's own face geometry: construct in place, never move.
    GasSolver(const GasSolver&) = delete;
    GasSolver& operator=(const GasSolver&) = delete;

    const mesh::Mesh& mesh() const { return *mesh_; }
    const GasSettings& settings() const { return settings_; }
    GasBoundary& boundary() { return boundary_; }
    GasState& state() { return state_; }
    const GasState& state() const { return state_; }

    // Prescribes eps at cell centres and faces (all time levels) from a function of position.
    void prescribeVoidage(const std::function<double(const Vec3&)>& voidage);
    // Sets the velocity and the face fluxes consistent with it (interpolated), at all time levels.
    void setVelocity(const std::function<Vec3(const Vec3&)>& velocity);
    // Sets p_rgh to the hydrostatic equilibrium of the pressure outlets (their mean p_rgh), or 0.
    void initialisePressure();

    GasStepReport advance(double dt);
    // The turbulence model's step after advance(dt) (segregated: k and e from the end-of-step velocity;
    // mu_t enters the next momentum equation). Only with a turbulence model (throws std::logic_error
    // otherwise).
    TurbulenceStepReport advanceTurbulence(double dt);
    // nullptr for a laminar gas: then no turbulence field exists.
    const RealizableKEpsilon* turbulence() const { return turbulence_.get(); }
    RealizableKEpsilon* turbulence() { return turbulence_.get(); }

    // p = p_rgh + rho g . x at the cell centres [Pa].
    ScalarField staticPressure() const;
    // Mass imbalance of each cell in the last step [m3/s]: sum of outward fluxes + V d(eps)/dt.
    const ScalarField& lastImbalance() const { return imbalance_; }
    // Least-squares cell gradient of p_rgh of the last pressure correction [Pa/m]: the coupling's pressure-
    // gradient force on the parcels. Not the Gauss gradient that pushes the gas (GasPressure.cpp): its grid-
    // scale truncation error, which the gas's viscous operator damps, a parcel integrates as a force. On the
    // stretched prisms of tests/stability/test_bad_cell_shapes.cpp it broke the parcels' energy budget.
    const VectorField& pressureGradient() const { return pressureGradientValues_; }
    // The solver's own structures (geometry, matrices, gradients, turbulence); its fields are the store's.
    std::size_t memoryBytes() const;
    GradientOrder gradientOrder() const { return gradientOrder_; }

    // Everything a bitwise-identical continuation needs (GasState, the fixed-flux boundary pressure):
    // written by saveCheckpoint, restored by loadCheckpoint on a solver built from the same mesh and
    // settings. loadCheckpoint throws std::runtime_error on a field whose length does not match the mesh.
    void saveCheckpoint(std::ostream& out) const;
    void loadCheckpoint(std::istream& in);

private:
    std::unique_ptr<graph::FieldStore> ownStore_;   // declared first: the fields below live in the store
    graph::FieldStore& store_;
    struct TimeWeights { double current = 1.0, old = 1.0, oldOld = 0.0; };
    TimeWeights timeWeights() const;
    void updateFaceVoidage();
    void updateBoundaryConditions();
    // Sets report.momentumDominance and dominantCell from the assembled matrix.
    void assembleMomentum(double dt, const TimeWeights& weights, GasStepReport& report);
    void solveMomentum(GasStepReport& report);
    void correctPressure(double dt, const TimeWeights& weights, bool finalCorrector, GasStepReport& report);
    void computeVelocityGradients();
    // ∇u of the old time levels, for the skewness part of the old face velocities in ddtCorr (GasPressure.cpp);
    // only on meshes with skewed faces. Called after the step's first assembleMomentum, whose ∇u is ∇u^n.
    void computeOldVelocityGradients(const TimeWeights& weights);
    ScalarField computeImbalance(double dt, const TimeWeights& weights) const;
    // d(eps)/dt of cell c over this step: the coupling's solids-flux rate if given, else the time levels'.
    double voidageRateAt(mesh::Index c, double dt, const TimeWeights& weights) const;

    std::shared_ptr<const mesh::Mesh> mesh_;
    GasSettings settings_;
    GasBoundary boundary_;
    FaceDeltas deltas_;
    std::shared_ptr<const MatrixPattern> pattern_;
    std::vector<char> velocityBoundaryFaces_, pressureBoundaryFaces_;
    GradientOrder gradientOrder_;
    // The non-orthogonal correctors the pressure solve runs: the setting's, or none where the deferred part is
    // zero (no face with a non-orthogonal vector k, and the linear gradient, whose face correction is k·∇p).
    // There the extra solve repeats the last one.
    int nonOrthogonalCorrectors_ = 0;
    LeastSquaresGradient velocityGradient_, pressureGradient_, voidageGradient_;
    // p_rgh on boundary faces: fixed on pressure outlets; elsewhere the value whose normal gradient gives
    // the prescribed flux (OpenFOAM's fixedFluxPressure), so the cell gradient next to an inlet or wall
    // sees the true normal pressure gradient (drag, viscous stress) instead of zero.
    std::vector<double> boundaryPressure_;
    GasState state_;
    CellMatrix momentum_, pressureEquation_;
    VectorField momentumSource_;             // right-hand side without the pressure gradient [N]
    ScalarField pressureCoefficient_;        // eps (Model A) or 1 (Model B)
    // pressureGradientValues_: the least-squares gradient of p_rgh (face corrections, skewness, boundary
    // pressure, parcels); pressureForceGradient_: the Gauss gradient, the gas's pressure force.
    VectorField velocityGradients_[3], pressureGradientValues_, pressureForceGradient_;   // the second adopted as gas.pressure_gradient
    HessianField velocityHessians_[3], pressureHessian_;
    // ∇u^n and ∇u^{n-1} (BDF2) per component: allocated only when FaceDeltas holds skewness vectors.
    VectorField oldVelocityGradients_[3], oldOldVelocityGradients_[3];
    ScalarField imbalance_;
    std::unique_ptr<FluxReconstruction> reconstruction_;   // only with VelocityUpdate::FaceFlux
    std::unique_ptr<mesh::CellClusters> pressureAggregates_;   // only with PressurePreconditioner::TwoLevelAggregation
    std::unique_ptr<RealizableKEpsilon> turbulence_;           // only with a turbulence model
};

} // namespace cgdem::gas
