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
    dem.wallContacts = [this](double dt) { compute(dt); };
    dem.onReorder = [this](const std::vector<std::size_t>& order) { reorder(order); };
}

std::int32_t WallContacts::edgeOf(mesh::Index a, mesh::Index b) const {
    const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
    const std::uint64_t key = (lo << 32) | hi;
    auto it = std::lower_bound(edgeLookup_.begin(), edgeLookup_.end(), std::make_pair(key, INT32_MIN));
    return (it != edgeLookup_.end() && it->first == key) ? it->second : -1;
}

void WallContacts::resizeSlots() {
    const std::size_t n = dem_->parcels.size();
    slotCount_.resize(n, 0);
    slotKey_.resize(n * kSlots, -1);
    slotNormal_.resize(n * kSlots, Vec3::Zero());
    slotSpring_.resize(n * kSlots, Vec3::Zero());
    if (dem_->rollingModel() && dem_->rollingModel()->needsHistory())
        slotRollingSpring_.resize(n * kSlots, Vec3::Zero());
}

void WallContacts::reorder(const std::vector<std::size_t>& order) {
    auto permute = [&](auto& column, std::size_t width) {
        if (column.empty()) return;
        auto copy = column;
        column.resize(order.size() * width);
        for (std::size_t k = 0; k < order.size(); ++k)
            for (std::size_t s = 0; s < width; ++s) column[k * width + s] = copy[order[k] * width + s];
    };
    permute(slotCount_, 1);
    permute(slotKey_, kSlots);
    permute(slotNormal_, kSlots);
    permute(slotSpring_, kSlots);
    permute(slotRollingSpring_, kSlots);
    candidateBuild_ = -1;
}

void WallContacts::refreshCandidates() {
    const auto& P = dem_->parcels;
    const std::size_t n = P.size();
    const double skin = dem_->skinDistance();
    std::vector<std::vector<mesh::Index>> found(n);
    tbb::parallel_for(Range(0, n, grain), [&](const Range& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) surface_->query(P.position[i], P.radius[i] + skin, found[i]);
    });
    candidateOffsets_.assign(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) candidateOffsets_[i + 1] = candidateOffsets_[i] + found[i].size();
    candidates_.resize(candidateOffsets_[n]);
    tbb::parallel_for(Range(0, n, grain), [&](const Range& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i)
            std::copy(found[i].begin(), found[i].end(), candidates_.begin() + candidateOffsets_[i]);
    });
    candidateBuild_ = dem_->neighbours.builds;
}

void WallContacts::compute(double dt) {
    auto& dem = *dem_;
    auto& P = dem.parcels;
    const std::size_t n = P.size();
    if (slotCount_.size() != n) resizeSlots();
    if (candidateBuild_ != dem.neighbours.builds) refreshCandidates();
    dem.wallForce.assign(n, Vec3::Zero());
    if (P.rotation) dem.wallTorque.assign(n, Vec3::Zero());
    const auto& S = *surface_;
    const RollingModel* rolling = dem.rollingModel();
    const bool rollingHistory = rolling && rolling->needsHistory();
    const double overlap = tbb::parallel_reduce(
        Range(0, n, grain), 0.0,
        [&](const Range& r, double maxOverlap) {
            std::vector<Candidate> contacts;
            for (std::size_t i = r.begin(); i < r.end(); ++i) {
                contacts.clear();
                const Vec3& x = P.position[i];
                const double radius = P.radius[i];
                for (std::uint32_t c = candidateOffsets_[i]; c < candidateOffsets_[i + 1]; ++c) {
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
                    contacts.push_back({key, q.point, dist, normal});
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
                std::vector<Candidate> kept;
                for (const Candidate& c : contacts) if (!shadowed(c)) kept.push_back(c);
                std::sort(kept.begin(), kept.end(), [](const Candidate& a, const Candidate& b) {
                    return a.distance != b.distance ? a.distance < b.distance : a.key < b.key;
                });
                if (kept.size() > static_cast<std::size_t>(kSlots)) kept.resize(kSlots);

                // Match history: by feature key, else by a nearly parallel normal (a contact that moved
                // onto a coplanar neighbour triangle keeps its spring).
                const std::size_t base = i * kSlots;
                std::array<std::int64_t, kSlots> oldKey{};
                std::array<Vec3, kSlots> oldNormal, oldSpring, oldRolling;
                const int oldCount = slotCount_[i];
                std::array<bool, kSlots> used{};
                for (int s = 0; s < oldCount; ++s) {
                    oldKey[s] = slotKey_[base + s];
                    oldNormal[s] = slotNormal_[base + s];
                    oldSpring[s] = slotSpring_[base + s];
                    if (rollingHistory) oldRolling[s] = slotRollingSpring_[base + s];
                }
                Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
                const PairProperties props = dem.wallProperties(i);
                for (std::size_t k = 0; k < kept.size(); ++k) {
                    const Candidate& c = kept[k];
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
                        in.rollingFriction = dem.settings().rollingFriction;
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
                slotCount_[i] = static_cast<std::uint8_t>(kept.size());
                dem.wallForce[i] = force;
                if (P.rotation) dem.wallTorque[i] = torque;
            }
            return maxOverlap;
        },
        [](double a, double b) { return std::max(a, b); });
    dem.noteOverlap(overlap);
}

std::size_t WallContacts::memoryBytes() const {
    auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return bytes(edgeLookup_) + bytes(candidateOffsets_) + bytes(candidates_) + bytes(slotCount_) + bytes(slotKey_) +
           bytes(slotNormal_) + bytes(slotSpring_) + bytes(slotRollingSpring_);
}

} // namespace cgdem::dem
