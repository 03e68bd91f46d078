#pragma once
// Parcel–wall contact against the wall patches of the mesh (mesh::WallSurface triangles). For each parcel
// the closest point of every nearby triangle is classified as a face, edge or vertex feature (Ericson,
// Real-Time Collision Detection §5.1.5); features are unique (an edge shared by two triangles, a vertex by
// many, count once), and the nearest feature wins over adjacent ones (Kremmer & Favier 2001; Su et al.
// 2011): an edge contact is dropped when a face of that edge is touched, a vertex contact when a face or
// edge holding the vertex is touched. A concave corner so gives one contact per face; a convex edge or
// corner gives one edge or vertex contact. The contact law is the pair law with R* = R_i, m* = m_i.
//
// Candidate triangles per parcel (closer than r + skin) are refreshed whenever the Verlet list is rebuilt;
// only parcels with candidates ("near-wall parcels", a thin layer along the walls) are visited each
// sub-step, and only they carry history: up to kSlots slots each (tangential and rolling springs), matched
// by feature key and, when a contact crosses onto a neighbouring coplanar triangle, by its normal. The
// slots follow their parcel by id from one refresh to the next (a parcel in contact is always near).
// Forces go into the system's sparse DemSystem::wallParcels / wallForce / wallTorque.
// Each patch contacts with its own parcel–wall material (DemSettings::wallMaterials); an edge or vertex
// shared by patches of different materials takes that of the first-listed patch among them.
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/dem/DemSystem.hpp"
#include "mesh/WallSurface.hpp"

namespace cgdem::dem {

enum class WallFeature : std::uint8_t { Face = 0, Edge = 1, Vertex = 2 };

struct ClosestPoint {
    Vec3 point = Vec3::Zero();
    WallFeature feature = WallFeature::Face;
    int local = 0;   // edge 0 (v0v1), 1 (v1v2), 2 (v2v0) or vertex 0..2 of the triangle
};
// Closest point of triangle (a, b, c) to p, and which feature holds it.
ClosestPoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

class WallContacts {
public:
    static constexpr int kSlots = 4;

    // Registers itself with the system's wall hook and reorder hook; `dem` must outlive it.
    WallContacts(DemSystem& dem, std::shared_ptr<const mesh::WallSurface> surface);
    void compute(double dt);
    const mesh::WallSurface& surface() const { return *surface_; }
    int contactsOf(std::size_t parcel) const;   // wall contacts of a parcel in the last pass
    std::size_t nearWallCount() const { return nearIds_.size(); }
    std::size_t memoryBytes() const;
    // Candidates and history slots (checkpoints; the parcels must be loaded first).
    void saveCheckpoint(std::ostream& out) const;
    void loadCheckpoint(std::istream& in);

private:
    struct Candidate {
        std::int64_t key;   // feature << 32 | index
        Vec3 point;
        double distance;
        Vec3 normal;        // unit, parcel → wall
        int material;       // DemSystem wall material of the feature
    };
    int materialOf(WallFeature feature, std::int64_t index) const;
    void refreshCandidates();
    std::int32_t edgeOf(mesh::Index a, mesh::Index b) const;

    DemSystem* dem_;
    std::shared_ptr<const mesh::WallSurface> surface_;
    std::vector<std::pair<std::uint64_t, std::int32_t>> edgeLookup_;   // (vertex pair key, edge), sorted
    std::vector<int> patchMaterial_;   // wall material of each surface patch
    long candidateBuild_ = -1;
    std::uint64_t parcelOrderSeen_ = 0;   // the store's parcel order version the near-wall indices belong to
    // Per near-wall parcel k (dem.wallParcels[k], increasing): its id, candidates, slots (kSlots each).
    std::vector<ParcelId> nearIds_;
    std::vector<std::uint32_t> candidateOffsets_, candidates_;
    std::vector<std::uint8_t> slotCount_;
    std::vector<std::int64_t> slotKey_;
    std::vector<Vec3> slotNormal_, slotSpring_, slotRollingSpring_;
};

} // namespace cgdem::dem
