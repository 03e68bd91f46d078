#pragma once
// The coupling subsystem of one run (phase Couple of engine/graph/Effect.hpp, after the DEM and gas branches joined):
//   mapVoidage (parcels → cell solids) → [smooth] → finishVoidage (ε, clamp) → [correct] (EMMS H_d per
//   parcel) → computeDrag (K_i, drag and pressure-gradient force per parcel) → exchange (cell K_k and the
//   explicit source for the gas, the held fluid force for the DEM).
// It works on plain arrays (cell velocity and pressure gradient of the gas, parcel columns of the DEM),
// so tests drive it without a task graph; the effects (Coupling*Effect.cpp) wire it to the gas's fields and
// DemSystem. All cell sums run serially in parcel order: results are bitwise independent of threads.
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/coupling/DiffusionSmoothing.hpp"
#include "engine/coupling/DragLaw.hpp"
#include "engine/coupling/EmmsCorrection.hpp"
#include "engine/coupling/GasVelocityReconstruction.hpp"
#include "engine/coupling/ParcelDrag.hpp"
#include "engine/coupling/VoidageMapping.hpp"
#include "engine/dem/FluidForces.hpp"
#include "engine/dem/ParcelArrays.hpp"
#include "engine/gas/CellFields.hpp"
#include "engine/graph/CaseParams.hpp"
#include "mesh/CellClusters.hpp"
#include "mesh/PointLocator.hpp"

namespace cgdem::coupling {

// The config's choices (engine/graph/CaseParams.hpp) under the coupling's names.
// Voidage smoothing: none, cell clusters (ClusterSmoothing.hpp) or diffusion (DiffusionSmoothing.hpp).
using Smoothing = cgdem::VoidageSmoothing;
// The gas velocity the drag sees at a parcel: its cell's value, or reconstructed from the cell gradient
// (GasVelocityReconstruction.hpp).
using GasVelocityAtParcel = cgdem::GasVelocityAtParcel;
// d(ε)/dt of the gas continuity: from the voidage of successive steps, or from the parcels' volume flux
// (SolidsFluxRate.hpp).
using VoidageRate = cgdem::VoidageRate;

struct CouplingSettings {
    std::string drag = "gidaspow";
    std::optional<std::string> dragCorrection;   // an EmmsRegistry name; none: no correction
    VoidageModel voidage = VoidageModel::Centroid;
    Smoothing smoothing = Smoothing::None;
    GasVelocityAtParcel gasVelocityAtParcel = GasVelocityAtParcel::Cell;
    VoidageRate voidageRate = VoidageRate::Positions;
    mesh::ClusterTarget clusterTarget = mesh::ClusterCellCount{8};
    double bandwidth = 0.0;            // diffusion [m]
    double minVoidage = 0.35;
    double gasDensity = 1.184;         // [kg/m³]
    double gasViscosity = 1.855e-5;    // [Pa s] (l μ under Π scaling)
    // Π scaling (engine/dem/CoarseGraining.hpp): the drag is that of one particle of the parcel's diameter.
    bool piScaling = false;
    Vec3 gravity{0.0, 0.0, -9.81};
    DragScaling dragScaling = DragScaling::Cubic;
    bool implicitDrag = true;          // parcel-side implicit drag (ParcelDrag.hpp)
    bool pressureGradientForce = true; // Model A: −V_p ∇p on every parcel
    bool sequential = false;           // coupling.scheme = "sequential" (CouplingSequentialEffect.cpp)
    CouplingParams correctionSource;   // bands / table file of drag_correction = "table"

    // Validated settings of a case with [gas] and [particles].
    static CouplingSettings fromParams(const CaseParams& params);
};

// What the coupling reads of the gas: interstitial cell velocity and the gradient of the solved pressure
// p_rgh = p − ρ_g g·x (∇p = ∇p_rgh + ρ_g g); either may be null (gas at rest, no pressure force).
struct GasFields {
    const gas::VectorField* velocity = nullptr;
    const gas::VectorField* pressureGradientRgh = nullptr;
};

class CouplingSystem {
public:
    CouplingSystem(CouplingSettings settings, std::shared_ptr<const mesh::Mesh> mesh,
                   const mesh::PointLocator& locator, const std::filesystem::path& caseDir = {});

    const CouplingSettings& settings() const { return settings_; }
    const mesh::Mesh& mesh() const { return *mesh_; }

    // --- voidage
    void mapVoidage(const dem::ParcelArrays& parcels);   // and the solids-flux rate (VoidageRate::SolidsFlux)
    void smooth();            // no-op for Smoothing::None; smooths the solids-flux rate with the solids
    void finishVoidage();     // ε = 1 − S/V, clamped at ε_min
    // --- gas velocity at the parcels (GasVelocityAtParcel::Gradient only; a no-op otherwise): reconstructs
    // u at every located parcel's position from the current gas velocity. correct() and computeDrag() use
    // these values when they are there for every parcel, the cell values otherwise.
    void reconstructGasVelocity(const dem::ParcelArrays& parcels, const GasFields& gas);
    // --- forces; `nonFluidForce[i]` = F_other without the pressure-gradient force (contacts, gravity) [N]
    void correct(const dem::ParcelArrays& parcels, const GasFields& gas);   // only with a correction
    void computeDrag(const dem::ParcelArrays& parcels, const std::vector<Vec3>& nonFluidForce, const GasFields& gas,
                     double dt);
    // Cell K_k and S_k for the next gas step: the parcels' predicted drag (ParcelDrag.hpp) linearised in the
    // gas velocity. With `received` (the DEM's fluid columns at the end of the gas step dt that just ended)
    // and that step's gas velocity, the run's momentum bookkeeping is updated first.
    void exchange(std::size_t nParcels, const std::vector<std::int32_t>& cells,
                  const dem::FluidForces* received = nullptr, const gas::VectorField* gasVelocity = nullptr,
                  double dt = 0.0);
    // Hands the fluid forces of the next gas step to the DEM (DemSystem::setFluidForces arguments).
    struct ParcelFluidForces {
        const std::vector<Vec3>& pressureForce;
        const std::vector<double>& coefficient;   // K_i for the implicit sub-steps, 0 = hold predictedDrag
        const std::vector<Vec3>& gasVelocity;
        const std::vector<Vec3>& predictedDrag;
    };
    ParcelFluidForces parcelFluidForces() const { return {pressureForce_, subStepCoefficient_, parcelGasVelocity_, dragForce_}; }

    // --- results
    const std::vector<double>& solids() const { return solids_; }                  // S_k before clamping [m³]
    const std::vector<double>& voidage() const { return voidage_; }                // ε_k as used
    // V_k ∂ε_k/∂t from the parcels' volume flux [m³/s]; empty unless VoidageRate::SolidsFlux.
    const std::vector<double>& voidageVolumeRate() const { return volumeRate_; }
    const std::vector<double>& exchangeCoefficient() const { return cellCoefficient_; }   // K_k [kg/(m³ s)]
    const std::vector<Vec3>& exchangeSource() const { return cellSource_; }               // S_k [N/m³]
    const std::vector<Vec3>& dragForce() const { return dragForce_; }             // per parcel [N]
    const std::vector<Vec3>& pressureForce() const { return pressureForce_; }     // per parcel [N]
    const std::vector<double>& parcelCoefficient() const { return parcelCoefficient_; }   // K_i [kg/s]
    const std::vector<double>& correctionFactor() const { return correction_; }   // H_d per parcel (or empty)
    const mesh::CellClusters* clusters() const { return clusters_ ? &*clusters_ : nullptr; }
    const EmmsCorrection* emms() const { return emms_.get(); }
    const GasVelocityReconstruction* gasVelocityReconstruction() const { return reconstruction_.get(); }
    // The gas velocity each parcel's drag was evaluated with in the last computeDrag [m/s].
    const std::vector<Vec3>& parcelGasVelocity() const { return parcelGasVelocity_; }
    const DragLaw& dragLaw() const { return *drag_; }
    long long clampedCells() const { return clampedCells_; }       // last finishVoidage
    long long clampedCellsTotal() const { return clampedTotal_; }  // over the run
    long long spreadCells() const { return spreadCells_; }
    double minVoidageSeen() const { return minVoidageSeen_; }      // smallest ε before clamping, over the run
    // Largest parcel volume over the volume of the cell holding its centre, and that parcel's diameter [m].
    struct LargestParcel {
        double volumeRatio = 0.0;
        double diameter = 0.0;
    };
    LargestParcel largestParcelToCell(const dem::ParcelArrays& parcels) const;
    // Why these parcels may make the gas unstable (empty if nothing stands out), for
    // SimulationState::instabilityCauses: parcels far larger than their cells with no smoothing.
    std::string instabilityCause(const dem::ParcelArrays& parcels) const;
    // Drag momentum over the run [N s]: charged to the gas (Σ V (S − K u^{n+1}) Δt) and received by the
    // parcels (Σ ∫ K (u − v) dt of their sub-steps). They differ by the semi-implicit lag of the gas side
    // (−K (u^{n+1} − u^n)) and by the sub-steps' departure from the single-step prediction; both vanish in
    // a steady state. Charging the difference to the gas in the next step would balance them exactly, but
    // as an explicit source of order K Δu it is unstable for a packed fine powder, so it is reported, not
    // applied.
    Vec3 momentumChargedToGas() const { return chargedToGas_; }
    Vec3 momentumReceivedByParcels() const { return receivedByParcels_; }
    double momentumScale() const { return momentumScale_; }        // Σ |predicted impulse| per step

    // The checkpoint section "coupling" (CouplingCheckpoint.cpp): every array and run counter above, so a
    // restored system is the one the uninterrupted run holds (output fields and summary figures included).
    void saveCheckpoint(std::ostream& out) const;
    void loadCheckpoint(std::istream& in);

    // K_i of one parcel (before the implicit factor) at voidage eps and slip |u − v| [kg/s].
    double parcelCoefficientAt(double eps, double slip, double primaryDiameter, double scaleFactor, double hd = 1.0) const;

private:
    CouplingSettings settings_;
    std::shared_ptr<const mesh::Mesh> mesh_;
    const mesh::PointLocator& locator_;
    std::unique_ptr<DragLaw> drag_;
    std::unique_ptr<EmmsCorrection> emms_;
    std::optional<mesh::CellClusters> clusters_;
    std::unique_ptr<DiffusionSmoothing> diffusion_;
    std::unique_ptr<GasVelocityReconstruction> reconstruction_;   // only with GasVelocityAtParcel::Gradient
    std::vector<Vec3> reconstructedGasVelocity_;                  // per parcel, from reconstructGasVelocity
    std::vector<double> solids_, voidage_, cellCoefficient_;
    std::vector<double> volumeRate_;    // V_k ∂ε_k/∂t [m³/s]
    std::vector<Vec3> cellSource_;
    std::vector<double> correction_, parcelCoefficient_, subStepCoefficient_;
    std::vector<Vec3> dragForce_, pressureForce_, gasSource_, parcelGasVelocity_;
    Vec3 chargedToGas_ = Vec3::Zero(), receivedByParcels_ = Vec3::Zero();
    double momentumScale_ = 0.0;
    Vec3 predictedImpulse_ = Vec3::Zero();   // Σ Δt F_predicted handed to the DEM at the last exchange
    double predictedScale_ = 0.0;
    long long clampedCells_ = 0, clampedTotal_ = 0, spreadCells_ = 0;
    double minVoidageSeen_ = 1.0;
};

// Parcel-to-cell volume ratio from which unsmoothed voidage is named as a likely cause of a divergence (a
// hint in the message only, never a refusal of its own): parcels twice the size of their tetrahedra (volume
// ratio up to 28) run unsmoothed (tests/stability/test_coupled_hard_cases.cpp); 3 mm parcels over 0.05 mm
// prism layers (ratio 22–39) diverge within 6 gas steps at any gas time step and run with diffusion
// smoothing of 6 mm (tests/stability/test_bad_cell_shapes.cpp).
constexpr double kLargeParcelToCellVolume = 10.0;

} // namespace cgdem::coupling
