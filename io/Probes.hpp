#pragma once
// Probes: the quantities of probes.csv, sampled from what the state publishes (no physics types here).
//
// What a subsystem must publish for each column (SimulationState):
//   <probe>, <pressure drop>  cell field "pressure" [Pa] (1 component): the value of the cell that contains
//                             the probe point (PointLocator); a drop is p(from) - p(to).
//   bed_height_m              parcelPositions and parcel field "diameter" (parcel diameter [m]).
//   kinetic_energy_j          parcel fields "velocity" (3 components, [m/s]) and "mass" (parcel mass [kg]);
//                             without "mass", m = rho_p pi d^3 / 6 from "diameter" and [particles] density
//                             (a parcel has the primary particles' density, Jurtz et al. 2020, Sec. 2.1).
//                             Translational only: sum of m |v|^2 / 2 over parcels.
//   min_voidage               cell field "voidage" (1 component): its minimum over the cells.
// A column whose inputs are not published is not written. A probe configured in a scene that publishes no
// pressure is refused, as is a probe point outside the mesh (InputError naming the probe and its point).
#include <span>
#include <string>
#include <vector>

#include "engine/graph/SimulationState.hpp"
#include "mesh/PointLocator.hpp"

namespace cgdem::io {

// Mean bed height from the parcels, Jurtz et al. (2020) Eq. 7 as we read it:
//     h_p = 2 sum_i V_i (z_i - z_bottom) / sum_i V_i ,   V_i = pi d_i^3 / 6,
// twice the volume-weighted mean height of the parcel centres above the distributor (the mesh's lowest
// point). For a uniform bed filling 0 <= z <= H the mean centre height is H/2, so h_p = H. 0 without parcels.
// positions: 3 per parcel [m]; diameters: 1 per parcel [m].
double meanBedHeight(std::span<const double> positions, std::span<const double> diameters, double bottom_m);

// sum_i m_i |v_i|^2 / 2 [J]; velocities: 3 per parcel [m/s], masses: 1 per parcel [kg].
double totalKineticEnergy(std::span<const double> velocities, std::span<const double> masses);

// The published field of that name, or nullptr.
const graph::SimulationState::OutputField* findField(const std::vector<graph::SimulationState::OutputField>& fields,
                                                     const std::string& name);

class ProbeSampler {
public:
    // Locates the probes (InputError "output.probe 'NAME' at [x, y, z]: outside the mesh") and decides the
    // columns from what `state` publishes. The state must outlive the sampler.
    ProbeSampler(const CaseParams& params, const graph::SimulationState& state);

    // The column names after "time_s", in the order sample() returns them.
    const std::vector<std::string>& columns() const { return columns_; }
    std::vector<double> sample() const;

    // Names of the columns that are pressures (probes and drops), for summary.json "pressure".
    const std::vector<std::string>& pressureColumns() const { return pressureColumns_; }
    // The probes.csv header after "time_s": the columns with their unit, pressures as NAME_pa (the other
    // columns carry it in their names already).
    std::vector<std::string> csvColumns() const;

private:
    const graph::SimulationState& state_;
    double bottom_ = 0.0;
    double particleDensity_ = 0.0;
    std::vector<mesh::Index> probeCells_;
    std::vector<std::pair<int, int>> drops_;   // indices into probeCells_: from, to
    bool bedHeight_ = false, kineticEnergy_ = false, minVoidage_ = false;
    std::vector<std::string> columns_, pressureColumns_;
};

// The axial voidage profile: cell-volume weighted mean voidage of the cells whose centre lies in each of
// `bins` equal slices of the mesh's z range (bins = 0: the mesh's own z resolution, the height over the
// mean z extent of its cells — nz for a structured box). Slices holding no cell centre are left out.
class VoidageProfile {
public:
    VoidageProfile(const mesh::Mesh& mesh, int bins);
    const std::vector<double>& z() const { return centres_; }   // slice centres [m]
    std::vector<double> sample(std::span<const double> voidage) const;

private:
    std::vector<int> cellSlice_;        // per cell: index into centres_
    std::vector<double> sliceVolume_;
    std::vector<double> centres_;
    std::vector<double> cellVolume_;
};

} // namespace cgdem::io
