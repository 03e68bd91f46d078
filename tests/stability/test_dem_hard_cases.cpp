// The pure-DEM hard cases as short real runs: every parcel value finite, no
// parcel lost (inserted − exited = present), the kinetic energy bounded by the free fall over the column.
#include <cmath>
#include <string>

#include "StabilityRun.hpp"

using namespace cgdem;
using stability::expectStable;
using stability::run;
using stability::writeCase;

namespace {

std::string demCase(const std::string& particles, double end, const std::string& gravity = "[0, 0, -9.81]") {
    return "[case]\ngravity = " + gravity + "\n[mesh]\nfile = \"box.geo\"\nsize = 0.005\nelements = \"hex\"\n"
           "[boundary.inlet]\ntype = \"wall\"\n[boundary.outlet]\ntype = \"pressure_outlet\"\n[boundary.walls]\ntype = \"wall\"\n"
           "[particles]\n" + particles + "\n[time]\nend = " + std::to_string(end) + "\n";
}

const double kFreeFall = std::sqrt(2.0 * 9.81 * 0.1);   // [m/s] over the 0.1 m column

} // namespace

// (b) zero parcels, pure DEM: the run steps through its time with nothing in it.
TEST(DemHardCases, ZeroParcels) {
    const auto w = run(writeCase("zero_parcels", demCase("diameter = 3e-3\ncount = 0\nfill = \"box [0, 0, 0] [0.04, 0.04, 0.05]\"", 0.02)));
    expectStable(w, 0.0, kFreeFall);
    EXPECT_EQ(w.inserted, 0);
    EXPECT_EQ(w.parcels, 0);
    EXPECT_GT(w.steps, 0);
}

// (c) every parcel leaves through the outlet: with gravity reversed 100 parcels "fall" out of the top
// (an upward fall of at most 0.095 m takes 0.14 s); every one is counted exited, none lost.
TEST(DemHardCases, AllParcelsLeaveThroughTheOutlet) {
    const auto w = run(writeCase("all_leave", demCase("density = 2523\ndiameter = 3e-3\ncount = 100\ncount_of = \"parcels\"\n"
                                                      "fill = \"box [0, 0, 0.005] [0.04, 0.04, 0.05]\"\nrestitution = 0.9\n"
                                                      "[coarse_graining]\nscale_factor = 2.0",
                                                      0.2, "[0, 0, 9.81]")));
    expectStable(w, 0.0, kFreeFall);
    EXPECT_EQ(w.inserted, 100);
    EXPECT_EQ(w.exited, 100);
    EXPECT_EQ(w.parcels, 0);
}
