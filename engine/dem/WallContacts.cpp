#include "engine/dem/WallContacts.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

namespace cgdem::dem {

namespace {
using Range = tbb::blocked_range<std::size_t>;
constexpr std::size_t grain = 256;
constexpr std::int64_t featureKey(WallFeature f, std::int64_t index) {
    return (static_cast<std::int64_t>(f) << 32) | index;
}
WallFeature featureOf(std::int64_t key) { return static_cast<WallFeature>(key >> 32); }
std::int64_t indexOf(std::int64_t key) { return key & 0xffffffffLL; }
} // namespace

ClosestPoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    // Ericson, Real-Time Collision Detection (2005), §5.1.5, with the Voronoi region reported.
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0.0 && d2 <= 0.0) return {a, WallFeature::Vertex, 0};
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0.0 && d4 <= d3) return {b, WallFeature::Vertex, 1};
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return {a + (d1 / (d1 - d3)) * ab, WallFeature::Edge, 0};
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0.0 && d5 <= d6) return {c, WallFeature::Vertex, 2};
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return {a + (d2 / (d2 - d6)) * ac, WallFeature::Edge, 2};
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
        return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), WallFeature::Edge, 1};
    const double denominator = 1.0 / (va + vb + vc);
    return {a + ab * (vb * denominator) + ac * (vc * denominator), WallFeature::Face, 0};
}

WallContacts::WallContacts(DemSystem& dem, std::shared_ptr<const mesh::WallSurface> surface)
    : dem_(&dem), surface_(std::move(surface)) {
    const auto& s = *surface_;
    edgeLookup_.reserve(s.edgeVertices.size());
    for (std::size_t e = 0; e < s.edgeVertices.size(); ++e) {
        const auto [a, b] = s.edgeVertices[e];
        const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
        edgeLookup_.emplace_back((lo << 32) | hi, static_cast<std::int32_t>(e));
    }
    std::sort(edgeLookup_.begin(), edgeLookup_.end());
    for (const std::string& patch : s.patchNames) patchMaterial_.push_back(dem.wallMaterialIndex(patch));
    dem.wallContacts = [this](double dt) { compute(dt); };
    parcelOrderSeen_ = dem.parcels.store.parcelOrderVersion();
}

std::int32_t WallContacts::edgeOf(mesh::Index a, mesh::Index b) const {
    const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
    const std::uint64_t key = (lo << 32) | hi;
    auto it = std::lower_bound(edgeLookup_.begin(), edgeLookup_.end(), std::make_pair(key, INT32_MIN));
    return (it != edgeLookup_.end() && it->first == key) ? it->second : -1;
}

int WallContacts::materialOf(WallFeature feature, std::int64_t index) const {
    const auto& S = *surface_;
    int patch = INT32_MAX;
    if (feature == WallFeature::Face) {
        patch = S.trianglePatch[index];
    } else if (feature == WallFeature::Edge) {
        for (const mesh::Index t : S.edgeTriangles[index]) if (t >= 0) patch = std::min(patch, S.trianglePatch[t]);
    } else {
        for (mesh::Index k = S.vertexTriangleOffsets[index]; k < S.vertexTriangleOffsets[index + 1]; ++k)
            patch = std::min(patch, S.trianglePatch[S.vertexTriangles[k]]);
    }
    return patchMaterial_[patch];
}

int WallContacts::contactsOf(std::size_t parcel) const {
    const auto& near = dem_->wallParcels;
    const auto it = std::lower_bound(near.begin(), near.end(), static_cast<std::uint32_t>(parcel));
    if (it == near.end() || *it != parcel || slotCount_.size() != near.size()) return 0;
    return slotCount_[static_cast<std::size_t>(it - near.begin())];
}

void WallContacts::refreshCandidates() {
    auto& dem = *dem_;
    const auto& P = dem.parcels;
    const auto& S = *surface_;
    const std::size_t n = P.size();
    const double skin = dem.skinDistance();
    // Fixed chunks of parcels, each collecting its near-wall parcels and their triangles (those closer than
    // r + skin, not only with overlapping bounding boxes), concatenated in chunk order: deterministic.
    const std::size_t chunks = (n + grain - 1) / grain;
    struct Found {
        std::vector<std::uint32_t> parcels, counts, triangles;
    };
    std::vector<Found> found(chunks);
    tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
        Found& out = found[c];
        std::vector<mesh::Index> hits;
        for (std::size_t i = c * grain; i < std::min(n, (c + 1) * grain); ++i) {
            const double reach = P.radius[i] + skin;
            S.query(P.position[i], reach, hits);
            std::uint32_t count = 0;
            for (const mesh::Index t : hits) {
                const auto& tv = S.triangleVertices[t];
                const ClosestPoint q = closestPointOnTriangle(P.position[i], S.vertices[tv[0]], S.vertices[tv[1]], S.vertices[tv[2]]);
                if ((q.point - P.position[i]).squaredNorm() >= reach * reach) continue;
                out.triangles.push_back(static_cast<std::uint32_t>(t));
                ++count;
            }
            if (count > 0) {
                out.parcels.push_back(static_cast<std::uint32_t>(i));
                out.counts.push_back(count);
            }
        }
    });
    std::vector<std::size_t> nearStart(chunks + 1, 0), candidateStart(chunks + 1, 0);
    for (std::size_t c = 0; c < chunks; ++c) {
        nearStart[c + 1] = nearStart[c] + found[c].parcels.size();
        candidateStart[c + 1] = candidateStart[c] + found[c].triangles.size();
    }
    const std::size_t nNear = nearStart[chunks];

    // Old slots by parcel id (only parcels with contacts carry history; ids are unique).
    const std::vector<ParcelId> oldIds = std::move(nearIds_);
    const std::vector<std::uint8_t> oldCount = std::move(slotCount_);
    const std::vector<std::int64_t> oldKey = std::move(slotKey_);
    const std::vector<Vec3> oldNormal = std::move(slotNormal_), oldSpring = std::move(slotSpring_),
                            oldRolling = std::move(slotRollingSpring_);
    std::vector<std::size_t> carried;
    for (std::size_t k = 0; k < oldCount.size(); ++k) if (oldCount[k] > 0) carried.push_back(k);
    std::sort(carried.begin(), carried.end(), [&](std::size_t a, std::size_t b) { return oldIds[a] < oldIds[b]; });

    const bool rollingHistory = dem.rollingModel() && dem.rollingModel()->needsHistory();
    dem.wallParcels.resize(nNear);
    nearIds_.resize(nNear);
    candidateOffsets_.assign(nNear + 1, 0);
    candidates_.resize(candidateStart[chunks]);
    slotCount_.assign(nNear, 0);
    slotKey_.assign(nNear * kSlots, -1);
    slotNormal_.assign(nNear * kSlots, Vec3::Zero());
    slotSpring_.assign(nNear * kSlots, Vec3::Zero());
    slotRollingSpring_.assign(rollingHistory ? nNear * kSlots : 0, Vec3::Zero());
    dem.wallForce.assign(nNear, Vec3::Zero());
    dem.wallTorque.assign(P.rotation ? nNear : 0, Vec3::Zero());
    tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
        const Found& in = found[c];
        std::size_t offset = candidateStart[c];
        std::copy(in.triangles.begin(), in.triangles.end(), candidates_.begin() + static_cast<std::ptrdiff_t>(offset));
        for (std::size_t m = 0; m < in.parcels.size(); ++m) {
            const std::size_t k = nearStart[c] + m;
            const std::uint32_t i = in.parcels[m];
            dem.wallParcels[k] = i;
            nearIds_[k] = P.id[i];
            offset += in.counts[m];
            candidateOffsets_[k + 1] = static_cast<std::uint32_t>(offset);
            auto it = std::lower_bound(carried.begin(), carried.end(), P.id[i],
                                       [&](std::size_t q, ParcelId id) { return oldIds[q] < id; });
            if (it == carried.end() || oldIds[*it] != P.id[i]) continue;
            slotCount_[k] = oldCount[*it];
            for (int s = 0; s < kSlots; ++s) {
                slotKey_[k * kSlots + s] = oldKey[*it * kSlots + s];
                slotNormal_[k * kSlots + s] = oldNormal[*it * kSlots + s];
                slotSpring_[k * kSlots + s] = oldSpring[*it * kSlots + s];
                if (rollingHistory) slotRollingSpring_[k * kSlots + s] = oldRolling[*it * kSlots + s];
            }
        }
    });
    candidateBuild_ = dem.neighbours.builds;
}

void WallContacts::compute(double dt) {
    auto& dem = *dem_;
    auto& P = dem.parcels;
    // Sorting or removal renumbers the parcels: the near-wall list is rebuilt (slots follow by id).
    if (parcelOrderSeen_ != dem.parcels.store.parcelOrderVersion()) {
        parcelOrderSeen_ = dem.parcels.store.parcelOrderVersion();
        candidateBuild_ = -1;
    }
    if (candidateBuild_ != dem.neighbours.builds || nearIds_.size() != dem.wallParcels.size()) refreshCandidates();
    const std::size_t nNear = dem.wallParcels.size();
    const auto& S = *surface_;
    const RollingModel* rolling = dem.rollingModel();
    const bool rollingHistory = rolling && rolling->needsHistory();
    const double overlap = tbb::parallel_reduce(
        Range(0, nNear, grain), 0.0,
        [&](const Range& r, double maxOverlap) {
            std::vector<Candidate> contacts, kept;
            for (std::size_t k = r.begin(); k < r.end(); ++k) {
                const std::size_t i = dem.wallParcels[k];
                contacts.clear();
                const Vec3& x = P.position[i];
                const double radius = P.radius[i];
                for (std::uint32_t c = candidateOffsets_[k]; c < candidateOffsets_[k + 1]; ++c) {
                    const mesh::Index t = static_cast<mesh::Index>(candidates_[c]);
                    const auto& tv = S.triangleVertices[t];
                    const ClosestPoint q = closestPointOnTriangle(x, S.vertices[tv[0]], S.vertices[tv[1]], S.vertices[tv[2]]);
                    const Vec3 toWall = q.point - x;
                    const double dist2 = toWall.squaredNorm();
                    if (dist2 >= radius * radius) continue;
                    std::int64_t key;
                    if (q.feature == WallFeature::Face) key = featureKey(WallFeature::Face, t);
                    else if (q.feature == WallFeature::Vertex) key = featureKey(WallFeature::Vertex, tv[q.local]);
                    else key = featureKey(WallFeature::Edge, edgeOf(tv[q.local], tv[(q.local + 1) % 3]));
                    if (std::any_of(contacts.begin(), contacts.end(), [&](const Candidate& k) { return k.key == key; }))
                        continue;
                    const double dist = std::sqrt(dist2);
                    // A face contact pushes along the face normal exactly; edges and vertices along the
                    // line to the closest point.
                    const Vec3 normal = q.feature == WallFeature::Face ? Vec3(-S.triangleNormals[t]) : Vec3(toWall / dist);
                    contacts.push_back({key, q.point, dist, normal, materialOf(featureOf(key), indexOf(key))});
                }
                // Nearest feature wins over adjacent ones.
                auto touchesFace = [&](mesh::Index t) {
                    const std::int64_t k = featureKey(WallFeature::Face, t);
                    return std::any_of(contacts.begin(), contacts.end(), [&](const Candidate& c) { return c.key == k; });
                };
                auto shadowed = [&](const Candidate& c) {
                    const std::int64_t index = indexOf(c.key);
                    if (featureOf(c.key) == WallFeature::Edge) {
                        const auto& et = S.edgeTriangles[index];
                        return touchesFace(et[0]) || (et[1] >= 0 && touchesFace(et[1]));
                    }
                    if (featureOf(c.key) == WallFeature::Vertex) {
                        for (mesh::Index k = S.vertexTriangleOffsets[index]; k < S.vertexTriangleOffsets[index + 1]; ++k)
                            if (touchesFace(S.vertexTriangles[k])) return true;
                        for (const Candidate& other : contacts) {
                            if (featureOf(other.key) != WallFeature::Edge) continue;
                            const auto& ev = S.edgeVertices[indexOf(other.key)];
                            if (ev[0] == index || ev[1] == index) return true;
                        }
                    }
                    return false;
                };
                kept.clear();
                for (const Candidate& c : contacts) if (!shadowed(c)) kept.push_back(c);
                std::sort(kept.begin(), kept.end(), [](const Candidate& a, const Candidate& b) {
                    return a.distance != b.distance ? a.distance < b.distance : a.key < b.key;
                });
                if (kept.size() > static_cast<std::size_t>(kSlots)) kept.resize(kSlots);

                // Match history: by feature key, else by a nearly parallel normal (a contact that moved
                // onto a coplanar neighbour triangle keeps its spring).
                const std::size_t base = k * kSlots;
                std::array<std::int64_t, kSlots> oldKey{};
                std::array<Vec3, kSlots> oldNormal, oldSpring, oldRolling;
                const int oldCount = slotCount_[k];
                std::array<bool, kSlots> used{};
                for (int s = 0; s < oldCount; ++s) {
                    oldKey[s] = slotKey_[base + s];
                    oldNormal[s] = slotNormal_[base + s];
                    oldSpring[s] = slotSpring_[base + s];
                    if (rollingHistory) oldRolling[s] = slotRollingSpring_[base + s];
                }
                Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
                for (std::size_t k = 0; k < kept.size(); ++k) {
                    const Candidate& c = kept[k];
                    const PairProperties props = dem.wallProperties(i, c.material);
                    int match = -1;
                    for (int s = 0; s < oldCount && match < 0; ++s) if (!used[s] && oldKey[s] == c.key) match = s;
                    for (int s = 0; s < oldCount && match < 0; ++s)
                        if (!used[s] && oldNormal[s].dot(c.normal) > 0.9999) match = s;
                    Vec3 spring = Vec3::Zero(), rollingSpring = Vec3::Zero();
                    if (match >= 0) {
                        used[match] = true;
                        spring = oldSpring[match];
                        if (rollingHistory) rollingSpring = oldRolling[match];
                    }
                    ContactKinematics kin;
                    kin.normal = c.normal;
                    kin.overlap = radius - c.distance;
                    kin.relativeVelocity = P.velocity[i];
                    // Lever arm to the contact point on the wall.
                    if (P.rotation) kin.relativeVelocity += c.distance * P.angularVelocity[i].cross(c.normal);
                    const ContactOutcome out = dem.contactLaw().evaluate(props, kin, spring, dt);
                    force += out.force;
                    if (P.rotation) torque += c.distance * c.normal.cross(out.tangentialForce);
                    if (rolling) {
                        RollingInput in;
                        in.normal = c.normal;
                        in.relativeAngularVelocity = P.angularVelocity[i];
                        in.normalForce = out.normalForce;
                        in.radius = radius;
                        in.normalStiffness = out.normalStiffness;
                        in.rollingInertia = dem.rollingInertia(i);
                        in.rollingFriction = dem.wallRollingFriction(c.material);
                        in.rollingDamping = dem.settings().rollingDamping;
                        in.dt = dt;
                        torque += rolling->torque(in, rollingSpring);
                    }
                    slotKey_[base + k] = c.key;
                    slotNormal_[base + k] = c.normal;
                    slotSpring_[base + k] = spring;
                    if (rollingHistory) slotRollingSpring_[base + k] = rollingSpring;
                    maxOverlap = std::max(maxOverlap, kin.overlap / (2.0 * radius));
                }
                slotCount_[k] = static_cast<std::uint8_t>(kept.size());
                dem.wallForce[k] = force;
                if (P.rotation) dem.wallTorque[k] = torque;
            }
            return maxOverlap;
        },
        [](double a, double b) { return std::max(a, b); });
    dem.noteOverlap(overlap);
}

std::size_t WallContacts::memoryBytes() const {
    auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return bytes(edgeLookup_) + bytes(nearIds_) + bytes(candidateOffsets_) + bytes(candidates_) + bytes(slotCount_) + bytes(slotKey_) +
           bytes(slotNormal_) + bytes(slotSpring_) + bytes(slotRollingSpring_);
}

} // namespace cgdem::dem
