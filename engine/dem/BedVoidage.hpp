#pragma once
// The mean voidage of a settled parcel bed: ε = 1 − Σ V_parcel / V_bed, where V_bed is the mesh volume
// between the bottom of the mesh z_0 and the mean bed height h_p = 2 Σ V_i (z_i − z_0) / Σ V_i (Jurtz et
// al. 2020, Eq. 7: for a uniform bed of height H the volume-weighted mean height is H / 2). Parcel volumes
// are π d³ / 6 of the parcel diameter, so the value does not depend on the coarse-graining factor.
// The mesh volume below a height counts each cell by the fraction of its z-extent below it: exact for
// columns with horizontal cell layers (the structured hexahedra of the box cases), an approximation of one
// cell layer otherwise.
#include "engine/dem/ParcelArrays.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::dem {

struct BedMeasures {
    double meanHeight = 0.0;    // h_p above the mesh bottom [m]
    double bedVolume = 0.0;     // mesh volume below z_0 + h_p [m³]
    double solidVolume = 0.0;   // Σ V_parcel [m³]
    double voidage = 1.0;       // 1 − solidVolume / bedVolume (1 without parcels)
};

// Mesh volume with z < height (cells split by the fraction of their z-extent below it).
double meshVolumeBelow(const mesh::Mesh& mesh, double height);

BedMeasures measureBed(const ParcelArrays& parcels, const mesh::Mesh& mesh);

} // namespace cgdem::dem
