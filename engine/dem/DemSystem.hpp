#pragma once
// The DEM subsystem of one run: parcels, the Verlet list, per-pair contact arrays with their history,
// and the phases of one sub-step in graph order (the DemSubstep phase, engine/graph/Effect.hpp):
//   drift (v += ½Δt F/m, x += Δt v) → neighbours → pair contacts → [walls] → [rolling] → gather → finish
//   (v += ½Δt F/m) — velocity Verlet for translation and rotation (LIGGGHTS' initial/final integrate).
// Pair forces are written per pair and gathered per parcel in a fixed order (own pairs, then reverse
// pairs, then walls, then body and fluid forces), so trajectories are bitwise identical for any thread
// count. Contact history is keyed by the pair (min id, max id) and survives rebuilds and spatial sorting.
#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/dem/CoarseGraining.hpp"
#include "engine/dem/ContactLaw.hpp"
#include "engine/dem/ContactModel.hpp"
#include "engine/dem/FluidForces.hpp"
#include "engine/dem/NeighbourList.hpp"
#include "engine/dem/ParcelArrays.hpp"
#include "engine/dem/RollingModel.hpp"
#include "engine/graph/CaseParams.hpp"

namespace cgdem::dem {

// Parcel–wall contact material of one boundary patch: the wall is the second body of the effective
// properties Y*, G* (LIGGGHTS conventions). Patches without one take the particles' material.
struct WallMaterial {
    std::string patch;
    double youngsModulus = 1e7;     // [Pa]
    double poissonRatio = 0.3;
    double restitution = 0.9;       // the e the contact law uses (scaled like the pairs' under restitution scaling)
    double friction = 0.3;
    double rollingFriction = 0.0;
};

struct DemSettings {
    Vec3 gravity{0.0, 0.0, -9.81};
    double dt = 0.0;                   // DEM step [s] (0 = not resolved)
    double skinFraction = 0.25;        // Verlet skin / parcel diameter
    CoarseGrainingRules coarseGraining;
    std::string contactModel = "hertz_mindlin";
    std::string rollingModel = "cdt";
    bool rotation = true;
    double density = 2500.0;
    double youngsModulus = 1e7;
    double poissonRatio = 0.3;
    double friction = 0.3;
    double rollingFriction = 0.0;      // between parcels; 0 with no wall rolling friction = no rolling node
    double rollingDamping = 0.3;
    double characteristicVelocity = 1.0;
    int sortInterval = 10;             // neighbour rebuilds between spatial sorts of the parcels (0 = never)
    std::vector<WallMaterial> wallMaterials;   // patches with their own parcel–wall properties
    // Size classes with their own scale factor: (primary diameter, l) of every class, when any class's l
    // differs from coarseGraining.scaleFactor; empty otherwise (every parcel has that l).
    std::vector<std::pair<double, double>> classScaleFactors;

    // Validated settings of a case (InputError naming the key on bad values).
    static DemSettings fromParams(const CaseParams& params);
    // Rolling resistance between parcels or against any wall: the rolling pass and its columns exist.
    bool needsRolling() const;
};

struct DemCounters {
    long long inserted = 0, exited = 0, lost = 0;
};

class DemSystem {
    // A system built without a run's store (a test, a tool) owns one; declared first, as parcels live in it.
    std::unique_ptr<graph::FieldStore> ownStore_;

public:
    explicit DemSystem(DemSettings settings);
    // The parcel columns are declared in `store` (a run's SimulationState::fields).
    DemSystem(DemSettings settings, graph::FieldStore& store);
    DemSystem(const DemSystem&) = delete;
    DemSystem& operator=(const DemSystem&) = delete;

    const DemSettings& settings() const { return settings_; }
    ParcelArrays parcels;
    // The gas's forces per parcel (coupling.fluid_force of the previous coupling); disabled = no gas.
    FluidForces fluid;
    // F_other of parcel i: contacts and gravity of its last gather, without the fluid forces [N].
    Vec3 nonFluidForce(std::size_t i) const;
    // Its average since the last coupling (FluidForces::otherImpulse); the instantaneous one before any.
    Vec3 averageNonFluidForce(std::size_t i) const;
    // Sets the fluid forces of the next gas step of length dt (FluidForces.hpp) and brings the parcels' force
    // up to date, so the first half-kick already sees them. predictedDrag[i] is the drag the gas was charged
    // for parcel i (held as the drag itself where coefficient[i] = 0); otherwise the drag is K (u − v) at
    // the current velocity, integrated implicitly.
    // Sequential coupling (coupling.scheme): the gas velocity at each parcel of the gas step just solved
    // replaces the one setFluidForces was given, and the drag of the first half-kick follows it.
    void updateFluidGasVelocity(const std::vector<Vec3>& gasVelocity);
    void setFluidForces(const std::vector<Vec3>& pressureForce, const std::vector<double>& coefficient,
                        const std::vector<Vec3>& gasVelocity, const std::vector<Vec3>& predictedDrag,
                        const std::vector<std::int32_t>& cells, double dt);

    // Adds one parcel of this system's material with diameter l d0 at rest; counts it as inserted.
    std::size_t insert(const Vec3& position, const Vec3& velocity, double primaryDiameter);
    // The l of a parcel of primaries d0: its size class's, else the coarse graining's.
    double scaleFactorOf(double primaryDiameter) const;
    // Removes the parcels with remove[i] set, counted as exited (through an outlet) or lost (elsewhere).
    void remove(const std::vector<char>& removeMask, bool exited);

    // --- phases of one sub-step, in graph order
    void drift(double dt);
    void updateNeighbours();
    void computePairContacts(double dt);
    void computeRolling(double dt);
    void gather();
    void finish(double dt, long step);
    // Extra contact forces (walls): called between rolling and gather; fills wallForce / wallTorque for the
    // parcels wallParcels (increasing indices: the parcels near a wall, sparse), gathered after the pairs.
    // Set by the wall subsystem; empty when there are no walls. Cleared when parcels are renumbered.
    std::function<void(double dt)> wallContacts;
    std::vector<std::uint32_t> wallParcels;
    std::vector<Vec3> wallForce, wallTorque;
    // Sorting and removal move every parcel column of the store; state indexed by parcel elsewhere (the wall
    // contacts' near-wall list) compares FieldStore::parcelOrderVersion.

    // All phases in order: a pure-DEM sub-step without the task graph.
    void step(double dt, long stepIndex = 0);
    // Forces of the current state without advancing (before the first drift, after insertions).
    void computeForces();

    // --- contact properties
    PairProperties pairProperties(std::size_t i, std::size_t j) const;
    // Against wall material `material` (wallMaterialIndex; 0 = the particles' own material).
    PairProperties wallProperties(std::size_t i, int material = 0) const;
    int wallMaterialIndex(const std::string& patch) const;
    double wallRollingFriction(int material) const { return wallMaterials_[material].rollingFriction; }
    const ContactLaw& contactLaw() const { return law_; }
    const RollingModel* rollingModel() const { return rolling_.get(); }
    double rollingInertia(std::size_t i) const;   // I_i + m_i r_i² (0 without rotation)
    double skinDistance() const;

    // --- per-pair arrays (indexed like neighbours.first/second): contact-pair fields of the store (adopted
    // when the scene uses them: rotation, a rolling model, its history; an unused one stays empty, no field).
    NeighbourList neighbours;
    struct Pairs {
        std::vector<Vec3> tangentialSpring;
        std::vector<Vec3> rollingSpring;      // only for a rolling model with history
        std::vector<Vec3> force;              // on the first parcel
        std::vector<Vec3> torqueFirst, torqueSecond;   // rotation only
        std::vector<Vec3> normal;             // rolling only: unit normal first → second
        std::vector<double> normalForce, normalStiffness;   // rolling only
        std::vector<Vec3> rollingTorque;      // rolling only: on the first parcel, minus on the second
        std::size_t memoryBytes() const;
    } pairs;

    // --- health and accounting
    DemCounters counters;
    // max δ / min(d_i, d_j) of the last pair pass and δ / d of the last wall pass. Kept apart because the
    // two passes run as concurrent tasks (DemEffect): a shared maximum would be a data race and the pair
    // pass, overwriting it, hid the wall overlaps.
    double maxOverlapRelative() const { return std::max(pairOverlapRelative_, wallOverlapRelative_); }
    void noteOverlap(double relative);                                  // the wall pass reports its maximum
    double kineticEnergy() const;      // translational + rotational [J]
    long stepsDone() const { return steps_; }
    long stepsInProcess() const { return stepsInProcess_; }   // not checkpointed: tells a restart apart
    std::size_t memoryBytes() const;      // everything: the parcel and pair fields and the other structures
    std::size_t structureBytes() const;   // what is not a field of the store (neighbour list, wall arrays)
    std::size_t bytesPerParcel() const;   // parcel columns + neighbour/pair arrays per parcel, at current size

    // Everything a bitwise-identical continuation needs (engine/dem/DemCheckpoint.cpp): parcel columns, fluid
    // forces with their drag impulses, wall forces, counters, the next id, the neighbour list with its reference positions and the
    // ids it was built with, every pair column (springs included), the step and sort counters.
    void saveCheckpoint(std::ostream& out) const;
    void loadCheckpoint(std::istream& in);

private:
    DemSystem(DemSettings settings, graph::FieldStore* store);
    void declarePairFields();   // the pair columns the scene uses, as contact-pair fields of the store
    void clearWallForces();
    // Effective radius and mass of a contact with this system's material and damping.
    PairProperties contactProperties(double radius, double mass, double youngs, double shear) const;
    struct PairHistory {
        std::vector<Vec3> tangentialSpring, rollingSpring;
    };
    void transferHistory(const std::vector<std::uint64_t>& oldKeys, const PairHistory& old);
    void resizePairs(std::size_t n);
    std::uint64_t pairKey(std::size_t i, std::size_t j) const;

    DemSettings settings_;
    std::unique_ptr<NormalContactModel> model_;
    std::unique_ptr<RollingModel> rolling_;
    ContactLaw law_;
    double effectiveYoungs_ = 0.0, effectiveShear_ = 0.0, beta_ = 0.0;
    // Size classes of their own l (and no Π scaling): every contact carries its own l (ContactLaw.hpp).
    bool ownContactScales_ = false;
    struct WallContactMaterial {
        double youngs = 0.0, shear = 0.0, beta = 0.0, friction = 0.0, rollingFriction = 0.0;   // Y*, G*, β_e, μ, μ_r
    };
    std::vector<WallContactMaterial> wallMaterials_;   // [0]: the particles' material, then settings_.wallMaterials
    bool forcesCurrent_ = false;
    int driftMovedFar_ = -1;   // set by drift (0/1: some parcel moved more than skin / 2), -1 = not known
    double pairOverlapRelative_ = 0.0, wallOverlapRelative_ = 0.0;
    long steps_ = 0;
    long stepsInProcess_ = 0;
    long rebuildsSinceSort_ = 0;
    ParcelId nextId_ = 0;
    std::vector<ParcelId> oldIds_;   // ids at the last build: keys of the current pair list
};

} // namespace cgdem::dem
