// The face-centred cubic lattice fill (engine/dem/Filling.hpp): a dense initial bed at a chosen solids
// fraction. Every lattice translation cell of edge a holds exactly 4 parcels, so the parcels counted in a
// block of n³ whole cells (shifted by a/4 so that the jitter, below a/4, moves no centre across its faces)
// give the solids fraction exactly: 4 n³ V_p / (n a)³ = φ. No pair may overlap, no parcel may leave the box,
// and the layers fill from the bottom up.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "DemTestSupport.hpp"
#include "engine/dem/Filling.hpp"
#include "mesh/InputError.hpp"

using namespace cgdem;
using namespace cgdem::dem;

namespace {
constexpr double d0 = 5e-3;
const FillBox column{Vec3::Zero(), Vec3(0.1, 0.08, 1.0)};

std::unique_ptr<DemSystem> latticeBed(std::size_t count, double fraction, unsigned seed = 3) {
    auto dem = std::make_unique<DemSystem>(demtest::baseSettings("hertz_mindlin", 0.5));
    fillLattice(*dem, column, count, d0, fraction, seed);
    return dem;
}
} // namespace

TEST(LatticeFill, HoldsTheRequestedSolidsFractionWithoutOverlap) {
    for (const double fraction : {0.45, 0.55, 0.7}) {
        const std::size_t count = 3000;
        auto dem = latticeBed(count, fraction);
        const auto& x = dem->parcels.position;
        ASSERT_EQ(x.size(), count);
        double minDistance = 1.0, top = 0.0;
        for (std::size_t i = 0; i < count; ++i) {
            const Vec3& p = x[i];
            ASSERT_TRUE((p.array() >= column.lower.array() + 0.5 * d0).all() &&
                        (p.array() <= column.upper.array() - 0.5 * d0).all())
                << "parcel " << i << " leaves the box";
            top = std::max(top, p.z());
            for (std::size_t j = i + 1; j < count; ++j) minDistance = std::min(minDistance, (x[j] - p).norm());
        }
        EXPECT_GE(minDistance, d0 * (1.0 - 1e-12)) << "fraction " << fraction;

        const double edge = d0 * std::cbrt(2.0 * std::numbers::pi / (3.0 * fraction));
        const double jitter = (edge / std::numbers::sqrt2 - d0) / 3.0;   // the first site is at lower + r + jitter
        const Vec3 from = column.lower + Vec3::Constant(0.5 * d0 + jitter + 0.25 * edge);
        // Whole cells below the partly filled top layer and inside the box.
        const Eigen::Vector3i cells(static_cast<int>(std::floor((column.upper.x() - d0) / edge)) - 1,
                                    static_cast<int>(std::floor((column.upper.y() - d0) / edge)) - 1,
                                    static_cast<int>(std::floor((top - from.z() - 0.5 * edge) / edge)));
        ASSERT_TRUE((cells.array() >= 2).all());
        const Vec3 to = from + edge * cells.cast<double>();
        long inside = 0;
        for (const Vec3& p : x) inside += (p.array() >= from.array()).all() && (p.array() < to.array()).all();
        const double parcelVolume = std::numbers::pi / 6.0 * d0 * d0 * d0;
        const double measured = inside * parcelVolume / (to - from).prod();
        std::printf("fraction %.2f: %d x %d x %d cells hold %ld parcels, solids %.6f, min distance %.4f d, top %.4f m\n",
                    fraction, cells.x(), cells.y(), cells.z(), inside, measured, minDistance / d0, top);
        EXPECT_NEAR(measured, fraction, 1e-9 * fraction);
        // Bottom-up: the bed height is what the count needs at that fraction (within two layers).
        const double section = (column.upper.x() - column.lower.x()) * (column.upper.y() - column.lower.y());
        EXPECT_NEAR(top, count * parcelVolume / (fraction * section), 2.0 * edge) << "fraction " << fraction;
    }
}

TEST(LatticeFill, IsDeterministicForASeedAndFillsTheTopLayerAtRandomSites) {
    auto a = latticeBed(1000, 0.5, 11), b = latticeBed(1000, 0.5, 11), c = latticeBed(1000, 0.5, 12);
    EXPECT_EQ(a->parcels.position, b->parcels.position);
    EXPECT_NE(a->parcels.position, c->parcels.position);
}

TEST(LatticeFill, RefusesACountTheRegionCannotHoldAndAFractionAboveTouching) {
    DemSystem dem(demtest::baseSettings("hertz_mindlin", 0.5));
    try {
        fillLattice(dem, FillBox{Vec3::Zero(), Vec3(0.05, 0.05, 0.05)}, 100000, d0, 0.5, 1);
        FAIL() << "expected an InputError";
    } catch (const InputError& error) {
        EXPECT_NE(std::string(error.what()).find("particles.count"), std::string::npos) << error.what();
    }
    EXPECT_THROW(fillLattice(dem, column, 10, d0, 0.75, 1), InputError);
}
