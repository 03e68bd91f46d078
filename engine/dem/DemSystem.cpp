#include "engine/dem/DemSystem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>

#include "mesh/InputError.hpp"

namespace cgdem::dem {

namespace {
using Range = tbb::blocked_range<std::size_t>;
constexpr std::size_t grain = 512;   // fixed chunks: deterministic reductions, little scheduling overhead

void requireRange(bool ok, const std::string& key, const std::string& expected, double value) {
    if (!ok) throw InputError(fmt::format("{}: expected {}, got {}", key, expected, value));
}
} // namespace

DemSettings DemSettings::fromParams(const CaseParams& params) {
    if (!params.particles) throw std::logic_error("DemSettings::fromParams: no [particles] section");
    const ParticleParams& p = *params.particles;
    requireRange(p.density > 0.0, "particles.density", "ρ > 0", p.density);
    requireRange(p.diameter > 0.0, "particles.diameter", "d > 0", p.diameter);
    requireRange(p.youngsModulus > 0.0, "particles.youngs_modulus", "Y > 0", p.youngsModulus);
    requireRange(p.poissonRatio > -1.0 && p.poissonRatio < 0.5, "particles.poisson_ratio", "-1 < ν < 0.5",
                 p.poissonRatio);
    requireRange(p.friction >= 0.0, "particles.friction", "μ ≥ 0", p.friction);
    requireRange(p.rollingFriction >= 0.0, "particles.rolling_friction", "μ_r ≥ 0", p.rollingFriction);
    requireRange(p.rollingDamping >= 0.0, "particles.rolling_damping", "η_r ≥ 0", p.rollingDamping);
    if (makeContactModel(p.contact)->needsCharacteristicVelocity())
        requireRange(p.characteristicVelocity > 0.0, "particles.characteristic_velocity", "V_c > 0",
                     p.characteristicVelocity);
    requireRange(p.neighbourSkin > 0.0, "particles.neighbour_skin", "a skin > 0 (fraction of the diameter)",
                 p.neighbourSkin);
    DemSettings s;
    s.gravity = Vec3(params.gravity[0], params.gravity[1], params.gravity[2]);
    s.coarseGraining = resolveCoarseGraining(p, params.coarseGraining,
                                             params.gas ? std::optional<double>(params.gas->density) : std::nullopt);
    s.dt = demTimeStep(p, s.coarseGraining, params.time).dt;
    s.skinFraction = p.neighbourSkin;
    s.contactModel = p.contact;
    s.rollingModel = p.rollingModel;
    s.rotation = p.rotation;
    s.density = s.coarseGraining.parcelDensity;   // ρ_p0, or ρ_CG under Π scaling
    s.youngsModulus = p.youngsModulus;
    s.poissonRatio = p.poissonRatio;
    s.friction = p.friction;
    s.rollingFriction = p.rollingFriction;
    s.rollingDamping = p.rollingDamping;
    s.characteristicVelocity = p.characteristicVelocity;
    if (p.sizeDistribution == SizeDistributionKind::Classes) {
        bool own = false;
        for (const SizeClassParams& sizeClass : p.sizeClasses) {
            const double l = sizeClass.scaleFactor.value_or(s.coarseGraining.scaleFactor);
            requireRange(l >= 1.0 && std::isfinite(l), "particles.size_class.scale_factor", "l ≥ 1", l);
            own = own || l != s.coarseGraining.scaleFactor;
            s.classScaleFactors.emplace_back(sizeClass.diameter, l);
        }
        if (!own) s.classScaleFactors.clear();
        if (own && s.coarseGraining.piScaling)
            throw InputError("particles.size_class.scale_factor: Π scaling has one gas viscosity l μ, so one l for all "
                             "parcels; remove the classes' scale_factor or use coarse_graining.contact_scaling");
        if (own && (s.coarseGraining.contactScaling == ContactScaling::Restitution ||
                    s.coarseGraining.contactScaling == ContactScaling::RestitutionL3))
            throw InputError("particles.size_class.scale_factor: the restitution scalings give e_CG of one l (Lu & "
                             "Benyahia); with classes of their own l use contact_scaling = \"l3\" or \"l2\"");
    }
    for (const BoundaryParams& b : params.boundaries) {
        if (b.type == BoundaryType::PressureOutlet) continue;
        if (!b.wallYoungsModulus && !b.wallPoissonRatio && !b.wallRestitution && !b.wallFriction && !b.wallRollingFriction)
            continue;
        const std::string key = "boundary." + b.name + ".";
        WallMaterial wall;
        wall.patch = b.name;
        wall.youngsModulus = b.wallYoungsModulus.value_or(p.youngsModulus);
        wall.poissonRatio = b.wallPoissonRatio.value_or(p.poissonRatio);
        wall.friction = b.wallFriction.value_or(p.friction);
        wall.rollingFriction = b.wallRollingFriction.value_or(p.rollingFriction);
        requireRange(wall.youngsModulus > 0.0, key + "youngs_modulus", "Y > 0", wall.youngsModulus);
        requireRange(wall.poissonRatio > -1.0 && wall.poissonRatio < 0.5, key + "poisson_ratio", "-1 < ν < 0.5",
                     wall.poissonRatio);
        requireRange(wall.friction >= 0.0, key + "friction", "μ ≥ 0", wall.friction);
        requireRange(wall.rollingFriction >= 0.0, key + "rolling_friction", "μ_r ≥ 0", wall.rollingFriction);
        if (wall.rollingFriction > 0.0 && !p.rotation)
            throw InputError(fmt::format("{}rolling_friction: rolling resistance acts on the angular velocity, but "
                                         "particles.rotation = false; enable rotation or set it to 0", key));
        if (b.wallRestitution) {
            const double e = *b.wallRestitution;
            requireRange(e > 0.0 && e <= 1.0, key + "restitution", "0 < e ≤ 1", e);
            // The restitution scalings change a wall's e as they change the pairs' (Lu & Benyahia).
            const bool scaled = s.coarseGraining.contactScaling == ContactScaling::Restitution ||
                                s.coarseGraining.contactScaling == ContactScaling::RestitutionL3;
            wall.restitution = scaled ? restitutionLuBenyahia(e, s.coarseGraining.scaleFactor,
                                                              params.coarseGraining.parcelVoidage)
                                      : e;
        } else {
            wall.restitution = s.coarseGraining.restitution;
        }
        s.wallMaterials.push_back(wall);
    }
    // The step must also hold the most damped contact: a wall of lower restitution damps more than the pairs,
    // and damping shortens the stable step (CoarseGraining.hpp, verletDampedStabilityLimit).
    double lowestRestitution = s.coarseGraining.restitution;
    for (const WallMaterial& wall : s.wallMaterials) lowestRestitution = std::min(lowestRestitution, wall.restitution);
    if (lowestRestitution < s.coarseGraining.restitution) {
        CoarseGrainingRules mostDamped = s.coarseGraining;
        mostDamped.restitution = lowestRestitution;
        s.dt = demTimeStep(p, mostDamped, params.time).dt;
    }
    // Model names are checked here so that `cgdem check` reports them.
    makeContactModel(s.contactModel);
    if (s.needsRolling()) makeRollingModel(s.rollingModel);
    return s;
}

bool DemSettings::needsRolling() const {
    return rollingFriction > 0.0 ||
           std::any_of(wallMaterials.begin(), wallMaterials.end(), [](const WallMaterial& w) { return w.rollingFriction > 0.0; });
}

DemSystem::DemSystem(DemSettings settings) : DemSystem(std::move(settings), nullptr) {}

DemSystem::DemSystem(DemSettings settings, graph::FieldStore& store) : DemSystem(std::move(settings), &store) {}

DemSystem::DemSystem(DemSettings settings, graph::FieldStore* store)
    : ownStore_(store ? nullptr : std::make_unique<graph::FieldStore>()), parcels(store ? *store : *ownStore_, settings.rotation),
      fluid(parcels.store), settings_(std::move(settings)), model_(makeContactModel(settings_.contactModel)),
      rolling_(settings_.needsRolling() ? makeRollingModel(settings_.rollingModel) : nullptr),
      law_(*model_, settings_.coarseGraining.contactLawScale(), settings_.coarseGraining.forceExponent) {
    if (rolling_ && !settings_.rotation)
        throw InputError("particles.rolling_friction: rolling resistance needs particles.rotation = true");
    declarePairFields();
    // Identical materials (one material for parcels and walls): 1/Y* = 2 (1 − ν²)/Y,
    // 1/G* = 2 · 2 (2 − ν)(1 + ν)/Y (LIGGGHTS conventions).
    const double nu = settings_.poissonRatio, youngs = settings_.youngsModulus;
    effectiveYoungs_ = youngs / (2.0 * (1.0 - nu * nu));
    effectiveShear_ = youngs / (2.0 * 2.0 * (2.0 - nu) * (1.0 + nu));
    beta_ = dampingBeta(settings_.coarseGraining.restitution);
    ownContactScales_ = !settings_.classScaleFactors.empty() && !settings_.coarseGraining.piScaling;
    wallMaterials_.push_back({effectiveYoungs_, effectiveShear_, beta_, settings_.friction, settings_.rollingFriction});
    // Two materials (LIGGGHTS conventions): 1/Y* = (1 − ν_p²)/Y_p + (1 − ν_w²)/Y_w,
    // 1/G* = 2 (2 − ν_p)(1 + ν_p)/Y_p + 2 (2 − ν_w)(1 + ν_w)/Y_w. A wall stiffer than the parcels raises Y* by at
    // most 2 over the pair value while R* and m* double, so its contact stays longer than 0.87 of a pair's
    // Hertz time (t_H ∝ (m*²/(R* Y*²))^(1/5)) and the pairs' time step covers it.
    for (const WallMaterial& wall : settings_.wallMaterials) {
        const double nuWall = wall.poissonRatio;
        const double inverseYoungs = (1.0 - nu * nu) / youngs + (1.0 - nuWall * nuWall) / wall.youngsModulus;
        const double inverseShear = 2.0 * (2.0 - nu) * (1.0 + nu) / youngs +
                                    2.0 * (2.0 - nuWall) * (1.0 + nuWall) / wall.youngsModulus;
        wallMaterials_.push_back({1.0 / inverseYoungs, 1.0 / inverseShear, dampingBeta(wall.restitution), wall.friction,
                                  wall.rollingFriction});
    }
}

int DemSystem::wallMaterialIndex(const std::string& patch) const {
    for (std::size_t k = 0; k < settings_.wallMaterials.size(); ++k)
        if (settings_.wallMaterials[k].patch == patch) return static_cast<int>(k + 1);
    return 0;
}

double DemSystem::scaleFactorOf(double primaryDiameter) const {
    for (const auto& [d0, l] : settings_.classScaleFactors)
        if (d0 == primaryDiameter) return l;
    return settings_.coarseGraining.scaleFactor;
}

std::size_t DemSystem::insert(const Vec3& position, const Vec3& velocity, double primaryDiameter) {
    const double l = scaleFactorOf(primaryDiameter);
    const double radius = 0.5 * l * primaryDiameter;
    const double mass = settings_.density * (4.0 / 3.0) * M_PI * radius * radius * radius;
    const std::size_t i = parcels.add(position, velocity, radius, mass, primaryDiameter, l, 0, nextId_++);
    ++counters.inserted;
    forcesCurrent_ = false;
    neighbours.invalidate();
    return i;
}

void DemSystem::remove(const std::vector<char>& removeMask, bool exited) {
    std::vector<char> keep(removeMask.size());
    long long removed = 0;
    for (std::size_t i = 0; i < removeMask.size(); ++i) {
        keep[i] = !removeMask[i];
        removed += removeMask[i] ? 1 : 0;
    }
    if (removed == 0) return;
    parcels.compact(keep);   // every parcel column of the store
    (exited ? counters.exited : counters.lost) += removed;
    clearWallForces();
    neighbours.invalidate();   // indices changed; the history is keyed by ids and survives the rebuild
}

void DemSystem::clearWallForces() {
    wallParcels.clear();
    wallForce.clear();
    wallTorque.clear();
}

double DemSystem::skinDistance() const {
    // A fraction of the smallest parcel diameter: a minimum does not depend on the summation order, so the
    // rebuild decisions are the same at any thread count.
    if (parcels.empty()) return 0.0;
    return settings_.skinFraction * 2.0 * *std::min_element(parcels.radius.begin(), parcels.radius.end());
}

std::uint64_t DemSystem::pairKey(std::size_t i, std::size_t j) const {
    const auto a = static_cast<std::uint64_t>(parcels.id[i]), b = static_cast<std::uint64_t>(parcels.id[j]);
    return a < b ? (a << 32) | b : (b << 32) | a;
}

PairProperties DemSystem::contactProperties(double radius, double mass, double youngs, double shear) const {
    PairProperties p;
    p.radius = radius;
    p.mass = mass;
    p.youngs = youngs;
    p.shear = shear;
    p.beta = beta_;
    p.friction = settings_.friction;
    p.characteristicVelocity = settings_.characteristicVelocity;
    return p;
}

PairProperties DemSystem::pairProperties(std::size_t i, std::size_t j) const {
    const double ri = parcels.radius[i], rj = parcels.radius[j];
    const double mi = parcels.mass[i], mj = parcels.mass[j];
    PairProperties p = contactProperties(ri * rj / (ri + rj), mi * mj / (mi + mj), effectiveYoungs_, effectiveShear_);
    if (ownContactScales_) {
        // Parcels of different l: the primaries' effective radius R0* from R_i / l_i, and l* = R* / R0*.
        const double li = parcels.scaleFactor[i], lj = parcels.scaleFactor[j];
        if (li == lj) {
            p.scaleFactor = li;
        } else {
            const double primaryI = ri / li, primaryJ = rj / lj;
            p.scaleFactor = p.radius / (primaryI * primaryJ / (primaryI + primaryJ));
        }
    }
    return p;
}

// A wall is a partner of infinite radius and mass: R* = R_i, m* = m_i (as in LIGGGHTS).
PairProperties DemSystem::wallProperties(std::size_t i, int material) const {
    const WallContactMaterial& wall = wallMaterials_[material];
    PairProperties p = contactProperties(parcels.radius[i], parcels.mass[i], wall.youngs, wall.shear);
    p.beta = wall.beta;
    p.friction = wall.friction;
    if (ownContactScales_) p.scaleFactor = parcels.scaleFactor[i];
    return p;
}

double DemSystem::rollingInertia(std::size_t i) const {
    if (!parcels.rotation) return 0.0;
    return parcels.inertia[i] + parcels.mass[i] * parcels.radius[i] * parcels.radius[i];
}

void DemSystem::resizePairs(std::size_t n) {
    pairs.tangentialSpring.assign(n, Vec3::Zero());
    pairs.force.assign(n, Vec3::Zero());
    if (parcels.rotation) {
        pairs.torqueFirst.assign(n, Vec3::Zero());
        pairs.torqueSecond.assign(n, Vec3::Zero());
    }
    if (rolling_) {
        pairs.normal.assign(n, Vec3::Zero());
        pairs.normalForce.assign(n, 0.0);
        pairs.normalStiffness.assign(n, 0.0);
        pairs.rollingTorque.assign(n, Vec3::Zero());
        if (rolling_->needsHistory()) pairs.rollingSpring.assign(n, Vec3::Zero());
    }
}

namespace {
template <class T>
void adoptPairColumn(graph::FieldStore& store, std::vector<T>& column, const char* name, const char* unit) {
    store.adopt<T>(graph::fieldSpec(name, "dem", graph::Location::ContactPair, unit, "", true), column);
}
} // namespace

void DemSystem::declarePairFields() {
    graph::FieldStore& store = parcels.store;
    adoptPairColumn(store, pairs.tangentialSpring, "dem.pair_tangential_spring", "m");
    if (rolling_ && rolling_->needsHistory()) adoptPairColumn(store, pairs.rollingSpring, "dem.pair_rolling_spring", "m");
    adoptPairColumn(store, pairs.force, "dem.pair_force", "N");
    if (parcels.rotation) {
        adoptPairColumn(store, pairs.torqueFirst, "dem.pair_torque_first", "N m");
        adoptPairColumn(store, pairs.torqueSecond, "dem.pair_torque_second", "N m");
    }
    if (rolling_) {
        adoptPairColumn(store, pairs.normal, "dem.pair_normal", "1");
        adoptPairColumn(store, pairs.normalForce, "dem.pair_normal_force", "N");
        adoptPairColumn(store, pairs.normalStiffness, "dem.pair_normal_stiffness", "N/m");
        adoptPairColumn(store, pairs.rollingTorque, "dem.pair_rolling_torque", "N m");
    }
}

std::size_t DemSystem::Pairs::memoryBytes() const {
    auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return bytes(tangentialSpring) + bytes(rollingSpring) + bytes(force) + bytes(torqueFirst) + bytes(torqueSecond) +
           bytes(normal) + bytes(normalForce) + bytes(normalStiffness) + bytes(rollingTorque);
}

void DemSystem::transferHistory(const std::vector<std::uint64_t>& oldKeys, const PairHistory& old) {
    // Only pairs with a non-zero spring carry history; sorted by key (unique keys: the sort is deterministic).
    const bool withRolling = !old.rollingSpring.empty() && !pairs.rollingSpring.empty();
    std::vector<std::size_t> carried;
    for (std::size_t p = 0; p < oldKeys.size(); ++p)
        if (old.tangentialSpring[p] != Vec3::Zero() || (withRolling && old.rollingSpring[p] != Vec3::Zero()))
            carried.push_back(p);
    if (carried.empty()) return;
    tbb::parallel_sort(carried.begin(), carried.end(),
                       [&](std::size_t a, std::size_t b) { return oldKeys[a] < oldKeys[b]; });
    tbb::parallel_for(Range(0, neighbours.pairCount(), grain), [&](const Range& r) {
        for (std::size_t p = r.begin(); p < r.end(); ++p) {
            const std::uint64_t key = pairKey(neighbours.first[p], neighbours.second[p]);
            auto it = std::lower_bound(carried.begin(), carried.end(), key,
                                       [&](std::size_t q, std::uint64_t k) { return oldKeys[q] < k; });
            if (it == carried.end() || oldKeys[*it] != key) continue;
            pairs.tangentialSpring[p] = old.tangentialSpring[*it];
            if (withRolling) pairs.rollingSpring[p] = old.rollingSpring[*it];
        }
    });
}

void DemSystem::updateNeighbours() {
    // The drift already compared the new positions with the list's reference ones (one pass fewer).
    const bool rebuild = neighbours.stale(parcels.size()) ||
                         (driftMovedFar_ >= 0 ? driftMovedFar_ == 1 : neighbours.needsRebuild(parcels));
    driftMovedFar_ = -1;
    if (!rebuild) return;
    // Keep the history of the old list by pair key (ids), not by index: indices change on sorting/removal.
    std::vector<std::uint64_t> oldKeys(neighbours.pairCount());
    tbb::parallel_for(Range(0, oldKeys.size(), 4096), [&](const Range& r) {
        for (std::size_t p = r.begin(); p < r.end(); ++p) {
            const auto a = static_cast<std::uint64_t>(oldIds_[neighbours.first[p]]);
            const auto b = static_cast<std::uint64_t>(oldIds_[neighbours.second[p]]);
            oldKeys[p] = a < b ? (a << 32) | b : (b << 32) | a;
        }
    });
    PairHistory old{std::move(pairs.tangentialSpring), std::move(pairs.rollingSpring)};
    const double skin = skinDistance();
    if (settings_.sortInterval > 0 && rebuildsSinceSort_++ % settings_.sortInterval == 0 && parcels.size() > 1) {
        const double maxRadius = *std::max_element(parcels.radius.begin(), parcels.radius.end());
        const std::vector<std::size_t> order = NeighbourList::spatialOrder(parcels, 2.0 * maxRadius + skin);
        parcels.permute(order);   // every parcel column of the store
        clearWallForces();
    }
    neighbours.build(parcels, skin);
    oldIds_ = parcels.id;
    resizePairs(neighbours.pairCount());
    transferHistory(oldKeys, old);
}

void DemSystem::noteOverlap(double relative) { wallOverlapRelative_ = relative; }

void DemSystem::computePairContacts(double dt) {
    const bool rotation = parcels.rotation;
    const bool keepNormals = rolling_ != nullptr;
    const auto& P = parcels;
    pairOverlapRelative_ = tbb::parallel_reduce(
        Range(0, neighbours.pairCount(), grain), 0.0,
        [&](const Range& r, double maxOverlap) {
            for (std::size_t p = r.begin(); p < r.end(); ++p) {
                const std::uint32_t i = neighbours.first[p], j = neighbours.second[p];
                const Vec3 d = P.position[j] - P.position[i];
                const double reach = P.radius[i] + P.radius[j];
                const double dist2 = d.squaredNorm();
                if (dist2 >= reach * reach) {
                    pairs.force[p].setZero();
                    pairs.tangentialSpring[p].setZero();
                    if (rotation) {
                        pairs.torqueFirst[p].setZero();
                        pairs.torqueSecond[p].setZero();
                    }
                    if (keepNormals) pairs.normalForce[p] = 0.0;
                    continue;
                }
                const double dist = std::sqrt(dist2);
                ContactKinematics c;
                c.normal = d / dist;
                c.overlap = reach - dist;
                c.relativeVelocity = P.velocity[i] - P.velocity[j];
                // Lever arms to the middle of the overlap (as LIGGGHTS' cri, crj): the arms then add up to the
                // centre distance and the pair conserves angular momentum exactly.
                const double armI = P.radius[i] - 0.5 * c.overlap, armJ = P.radius[j] - 0.5 * c.overlap;
                if (rotation)
                    c.relativeVelocity += (armI * P.angularVelocity[i] + armJ * P.angularVelocity[j]).cross(c.normal);
                const ContactOutcome out = law_.evaluate(pairProperties(i, j), c, pairs.tangentialSpring[p], dt);
                pairs.force[p] = out.force;
                if (rotation) {
                    const Vec3 arm = c.normal.cross(out.tangentialForce);
                    pairs.torqueFirst[p] = armI * arm;
                    pairs.torqueSecond[p] = armJ * arm;
                }
                if (keepNormals) {
                    pairs.normal[p] = c.normal;
                    pairs.normalForce[p] = out.normalForce;
                    pairs.normalStiffness[p] = out.normalStiffness;
                }
                maxOverlap = std::max(maxOverlap, c.overlap / (2.0 * std::min(P.radius[i], P.radius[j])));
            }
            return maxOverlap;
        },
        [](double a, double b) { return std::max(a, b); });
}

void DemSystem::computeRolling(double dt) {
    if (!rolling_) return;
    const bool history = rolling_->needsHistory();
    tbb::parallel_for(Range(0, neighbours.pairCount(), grain), [&](const Range& r) {
        Vec3 none = Vec3::Zero();
        for (std::size_t p = r.begin(); p < r.end(); ++p) {
            Vec3& spring = history ? pairs.rollingSpring[p] : none;
            if (pairs.normalForce[p] == 0.0) {
                pairs.rollingTorque[p].setZero();
                spring.setZero();
                continue;
            }
            const std::uint32_t i = neighbours.first[p], j = neighbours.second[p];
            RollingInput in;
            in.normal = pairs.normal[p];
            in.relativeAngularVelocity = parcels.angularVelocity[i] - parcels.angularVelocity[j];
            in.normalForce = pairs.normalForce[p];
            in.radius = parcels.radius[i] * parcels.radius[j] / (parcels.radius[i] + parcels.radius[j]);
            in.normalStiffness = pairs.normalStiffness[p];
            in.rollingInertia = 1.0 / (1.0 / rollingInertia(i) + 1.0 / rollingInertia(j));
            in.rollingFriction = settings_.rollingFriction;
            in.rollingDamping = settings_.rollingDamping;
            in.dt = dt;
            pairs.rollingTorque[p] = rolling_->torque(in, spring);
        }
    });
}

void DemSystem::gather() {
    const bool rotation = parcels.rotation;
    const bool rolling = rolling_ != nullptr;
    const bool withFluid = fluid.enabled();
    const Vec3 g = settings_.gravity;
    tbb::parallel_for(Range(0, parcels.size(), grain), [&](const Range& r) {
        // The near-wall parcels of this chunk, walked along with i (wallParcels is increasing).
        std::size_t wall = static_cast<std::size_t>(
            std::lower_bound(wallParcels.begin(), wallParcels.end(), static_cast<std::uint32_t>(r.begin())) - wallParcels.begin());
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
            // Fixed order: own pairs, reverse pairs (both in pair order), walls, body and fluid forces.
            Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
            for (std::uint32_t p = neighbours.firstOffsets[i]; p < neighbours.firstOffsets[i + 1]; ++p) {
                force += pairs.force[p];
                if (rotation) torque += pairs.torqueFirst[p];
                if (rolling) torque += pairs.rollingTorque[p];
            }
            for (std::uint32_t q = neighbours.secondOffsets[i]; q < neighbours.secondOffsets[i + 1]; ++q) {
                const std::uint32_t p = neighbours.secondPairs[q];
                force -= pairs.force[p];
                if (rotation) torque += pairs.torqueSecond[p];
                if (rolling) torque -= pairs.rollingTorque[p];
            }
            if (wall < wallParcels.size() && wallParcels[wall] == i) {
                force += wallForce[wall];
                if (rotation) torque += wallTorque[wall];
                ++wall;
            }
            force += parcels.mass[i] * g;
            if (withFluid) force += fluid.heldForce()[i];   // the drag joins in finish()
            parcels.force[i] = force;
            if (rotation) parcels.torque[i] = torque;
        }
    });
    forcesCurrent_ = true;
}

void DemSystem::computeForces() {
    updateNeighbours();
    computePairContacts(0.0);
    if (wallContacts) wallContacts(0.0);
    computeRolling(0.0);
    gather();
    if (fluid.enabled()) {
        tbb::parallel_for(Range(0, parcels.size(), grain), [&](const Range& r) {
            for (std::size_t i = r.begin(); i < r.end(); ++i) {
                const double k = fluid.dragCoefficient()[i];
                if (k > 0.0) fluid.dragForce()[i] = k * (fluid.gasVelocity()[i] - parcels.velocity[i]);
                parcels.force[i] += fluid.dragForce()[i];
            }
        });
    }
}

Vec3 DemSystem::averageNonFluidForce(std::size_t i) const {
    if (!fluid.enabled() || !(fluid.elapsed > 0.0)) return nonFluidForce(i);
    return fluid.otherImpulse()[i] / fluid.elapsed;
}

Vec3 DemSystem::nonFluidForce(std::size_t i) const {
    if (!fluid.enabled()) return parcels.force[i];
    return parcels.force[i] - fluid.heldForce()[i] - fluid.dragForce()[i];
}

void DemSystem::updateFluidGasVelocity(const std::vector<Vec3>& gasVelocity) {
    if (!fluid.enabled() || gasVelocity.size() != parcels.size())
        throw std::logic_error("DemSystem::updateFluidGasVelocity: no fluid forces or columns of another parcel count");
    const bool current = forcesCurrent_;
    tbb::parallel_for(std::size_t(0), parcels.size(), [&](std::size_t i) {
        fluid.gasVelocity()[i] = gasVelocity[i];
        const double k = fluid.dragCoefficient()[i];
        if (!(k > 0.0)) return;   // a held drag keeps its prediction
        const Vec3 drag = k * (gasVelocity[i] - parcels.velocity[i]);
        if (current) parcels.force[i] += drag - fluid.dragForce()[i];
        fluid.dragForce()[i] = drag;
    });
}

void DemSystem::setFluidForces(const std::vector<Vec3>& pressureForce, const std::vector<double>& coefficient,
                               const std::vector<Vec3>& gasVelocity, const std::vector<Vec3>& predictedDrag,
                               const std::vector<std::int32_t>& cells, double dt) {
    const std::size_t n = parcels.size();
    if (pressureForce.size() != n || coefficient.size() != n || gasVelocity.size() != n || predictedDrag.size() != n ||
        cells.size() != n)
        throw std::logic_error("DemSystem::setFluidForces: columns of another parcel count");
    if (!fluid.enabled()) fluid.enable();
    const bool current = forcesCurrent_;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 other = current ? nonFluidForce(i) : Vec3::Zero();
        fluid.heldForce()[i] = pressureForce[i];
        fluid.dragCoefficient()[i] = coefficient[i];
        fluid.gasVelocity()[i] = gasVelocity[i];
        fluid.dragForce()[i] = coefficient[i] > 0.0 ? Vec3(coefficient[i] * (gasVelocity[i] - parcels.velocity[i])) : predictedDrag[i];
        fluid.couplingCell()[i] = cells[i];
        fluid.unchargedImpulse()[i] = -dt * predictedDrag[i];
        fluid.otherImpulse()[i].setZero();
        if (current) parcels.force[i] = other + fluid.heldForce()[i] + fluid.dragForce()[i];
    }
    fluid.clearRemoved();
    fluid.elapsed = 0.0;
}

void DemSystem::drift(double dt) {
    if (!forcesCurrent_) computeForces();
    const bool rotation = parcels.rotation;
    const bool withFluid = fluid.enabled();
    const bool stale = neighbours.stale(parcels.size());
    const bool movedFar = tbb::parallel_reduce(
        Range(0, parcels.size(), grain), stale,
        [&](const Range& r, bool moved) {
            for (std::size_t i = r.begin(); i < r.end(); ++i) {
                if (withFluid && fluid.dragCoefficient()[i] > 0.0) {
                    // The implicit drag acts in finish() only (FluidForces.hpp).
                    parcels.velocity[i] += (0.5 * dt / parcels.mass[i]) * (parcels.force[i] - fluid.dragForce()[i]);
                } else {
                    parcels.velocity[i] += (0.5 * dt / parcels.mass[i]) * parcels.force[i];
                    if (withFluid) fluid.unchargedImpulse()[i] += (0.5 * dt) * fluid.dragForce()[i];
                }
                parcels.position[i] += dt * parcels.velocity[i];
                if (rotation) parcels.angularVelocity[i] += (0.5 * dt / parcels.inertia[i]) * parcels.torque[i];
                if (!moved) moved = neighbours.movedFar(i, parcels.position[i]);
            }
            return moved;
        },
        [](bool a, bool b) { return a || b; });
    driftMovedFar_ = movedFar ? 1 : 0;
}

void DemSystem::finish(double dt, long step) {
    const bool rotation = parcels.rotation;
    const bool withFluid = fluid.enabled();
    // First parcel (lowest index) with a non-finite state, or size() if none: deterministic.
    const std::size_t n = parcels.size();
    const std::size_t bad = tbb::parallel_reduce(
        Range(0, n, grain), n,
        [&](const Range& r, std::size_t found) {
            for (std::size_t i = r.begin(); i < r.end(); ++i) {
                const double halfKick = 0.5 * dt / parcels.mass[i];
                if (withFluid) {
                    fluid.otherImpulse()[i] += dt * (parcels.force[i] - fluid.heldForce()[i]);
                    const double k = fluid.dragCoefficient()[i];
                    if (k > 0.0) {
                        // Backward Euler of the drag over the whole sub-step (FluidForces.hpp).
                        const double kick = 2.0 * halfKick;
                        parcels.velocity[i] = (parcels.velocity[i] + halfKick * parcels.force[i] + kick * k * fluid.gasVelocity()[i]) /
                                              (1.0 + kick * k);
                        fluid.dragForce()[i] = k * (fluid.gasVelocity()[i] - parcels.velocity[i]);
                        fluid.unchargedImpulse()[i] += dt * fluid.dragForce()[i];
                    } else {
                        parcels.velocity[i] += halfKick * (parcels.force[i] + fluid.dragForce()[i]);
                        fluid.unchargedImpulse()[i] += (0.5 * dt) * fluid.dragForce()[i];
                    }
                    parcels.force[i] += fluid.dragForce()[i];
                } else {
                    parcels.velocity[i] += halfKick * parcels.force[i];
                }
                if (rotation) parcels.angularVelocity[i] += (0.5 * dt / parcels.inertia[i]) * parcels.torque[i];
                const bool finite = parcels.position[i].allFinite() && parcels.velocity[i].allFinite() &&
                                    (!rotation || parcels.angularVelocity[i].allFinite());
                if (!finite && i < found) found = i;
            }
            return found;
        },
        [](std::size_t a, std::size_t b) { return std::min(a, b); });
    ++steps_;
    ++stepsInProcess_;
    if (withFluid) fluid.elapsed += dt;
    if (bad < n)
        throw InstabilityError(fmt::format(
            "DEM step {} (sub-step {} of this run): parcel id {} has a non-finite position or velocity "
            "(check: nan); max overlap {:.3g} of the diameter — reduce time.dem_dt",
            step, steps_, parcels.id[bad], maxOverlapRelative()));
}

void DemSystem::step(double dt, long stepIndex) {
    drift(dt);
    updateNeighbours();
    computePairContacts(dt);
    if (wallContacts) wallContacts(dt);
    computeRolling(dt);
    gather();
    finish(dt, stepIndex);
}

double DemSystem::kineticEnergy() const {
    return tbb::parallel_deterministic_reduce(
        Range(0, parcels.size(), grain), 0.0,
        [&](const Range& r, double sum) {
            for (std::size_t i = r.begin(); i < r.end(); ++i) {
                sum += 0.5 * parcels.mass[i] * parcels.velocity[i].squaredNorm();
                if (parcels.rotation) sum += 0.5 * parcels.inertia[i] * parcels.angularVelocity[i].squaredNorm();
            }
            return sum;
        },
        std::plus<double>());
}

std::size_t DemSystem::memoryBytes() const { return parcels.memoryBytes() + pairs.memoryBytes() + structureBytes(); }

std::size_t DemSystem::structureBytes() const {
    auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return neighbours.memoryBytes() + fluid.memoryBytes() + bytes(wallParcels) + bytes(wallForce) + bytes(wallTorque) + bytes(oldIds_);
}

std::size_t DemSystem::bytesPerParcel() const {
    return parcels.empty() ? parcels.bytesPerParcel() : memoryBytes() / parcels.size();
}

} // namespace cgdem::dem
