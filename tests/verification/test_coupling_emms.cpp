// EMMS corrections (Yang et al. 2003; Zhang et al. 2010): spot values of the published fits to 1e-3
// relative, clipping to (0, 1], user power-law band tables from the config, CSV tables, and the written
// H_d table.
#include "TestFolder.hpp"
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/coupling/CsvCorrectionTable.hpp"
#include "engine/coupling/EmmsCorrection.hpp"
#include "engine/coupling/PowerLawBands.hpp"
#include "mesh/InputError.hpp"

using namespace cgdem;
using namespace cgdem::coupling;

namespace {
// The spot values are given to three significant figures: half a unit of the third digit (≤ 1.3e-3
// relative) is the tightest check they allow.
double halfLastDigit(double value) { return 0.5 * std::pow(10.0, std::floor(std::log10(value)) - 2); }

std::unique_ptr<EmmsCorrection> make(const std::string& name, CouplingParams p = {}) {
    p.dragCorrection = name;
    return makeEmmsCorrection(p, cgdem::test::testFolder());
}
} // namespace

TEST(Emms, Yang2003SpotValues) {
    auto yang = make("yang2003");
    // Spot values of Yang et al. 2003's ω; H_d = ω ε^2.65.
    const std::pair<double, double> omega[] = {{0.80, 0.767}, {0.90, 0.0505}, {0.95, 0.0213}, {0.99, 0.672}};
    for (auto [eps, w] : omega) EXPECT_NEAR(yang->raw(eps, 5.0) / std::pow(eps, 2.65), w, halfLastDigit(w)) << eps;
    EXPECT_DOUBLE_EQ(yang->correction(0.6, 5.0), 1.0);   // Ergun side: no correction
    // The published jump at 0.82 (≈ 40 %) is kept.
    const double below = yang->raw(0.82, 1.0), above = yang->raw(0.82 + 1e-9, 1.0);
    EXPECT_GT(std::abs(below - above) / below, 0.3);
}

TEST(Emms, Zhang2010SpotValues) {
    auto zhang = make("zhang2010");
    const double spots[][3] = {{0.80, 1, 0.0381}, {0.80, 10, 0.0873}, {0.90, 1, 0.105},
                               {0.90, 10, 0.196}, {0.95, 1, 0.158},  {0.95, 10, 0.293}};
    for (const auto& s : spots) EXPECT_NEAR(zhang->correction(s[0], s[1]), s[2], halfLastDigit(s[2])) << s[0] << "," << s[1];
    EXPECT_DOUBLE_EQ(zhang->correction(0.5, 10.0), 1.0);   // outside every band
    // Every value used lies in (0, 1].
    for (double eps = 0.6; eps <= 1.0; eps += 0.001)
        for (double re : {0.0, 1.0, 100.0, 1000.0}) {
            const double h = zhang->correction(eps, re);
            ASSERT_TRUE(h > 0.0 && h <= 1.0) << eps << " " << re;
        }
}

TEST(Emms, UserBandsFromTheConfigReproduceZhang) {
    CouplingParams p;
    auto builtIn = make("zhang2010");
    p.emmsBands = {{0.712, 0.976, {0.99, -2.09, 0.08, 1.33}, {25.28, -79.46, 83.31, -29.12}, {0.91, 4.52, -11.89, 6.76}}};
    p.emmsScale = 1.376;
    auto user = make("table", p);
    for (double eps : {0.75, 0.8, 0.9, 0.95}) EXPECT_DOUBLE_EQ(user->correction(eps, 3.0), builtIn->correction(eps, 3.0));
    EXPECT_DOUBLE_EQ(user->correction(0.99, 3.0), 1.0);
    EXPECT_THROW(make("table", CouplingParams{}), InputError);
}

TEST(Emms, CsvTableInterpolatesBilinearAndClips) {
    std::filesystem::create_directories(cgdem::test::testFolder());
    const auto file = cgdem::test::testFolder() / "hd.csv";
    // H = 0.1 + eps_index * 0.2 + re_index * 0.1 on a 2 x 2 grid.
    std::ofstream(file) << "voidage,reynolds,H_d\n0.7,1,0.1\n0.7,11,0.2\n0.9,1,0.3\n0.9,11,0.4\n";
    CouplingParams p;
    p.emmsFile = file;
    auto table = make("table", p);
    EXPECT_NEAR(table->correction(0.8, 6.0), 0.25, 1e-12);
    EXPECT_NEAR(table->correction(0.75, 1.0), 0.15, 1e-12);
    EXPECT_NEAR(table->correction(0.5, 100.0), 0.2, 1e-12);   // clipped to the corner (0.7, 11)
    std::ofstream(file) << "voidage,reynolds,H_d\n0.7,1,0.1\n0.7,x,0.2\n";
    try {
        make("table", p);
        FAIL();
    } catch (const InputError& e) { EXPECT_NE(std::string(e.what()).find("hd.csv:3"), std::string::npos) << e.what(); }
}

TEST(Emms, WrittenTableHoldsTheValuesUsed) {
    auto zhang = make("zhang2010");
    const std::string csv = correctionTableCsv(*zhang);
    std::istringstream in(csv);
    std::string header, row;
    std::getline(in, header);
    EXPECT_EQ(header.rfind("voidage,Re=0", 0), 0u);
    int rows = 0;
    while (std::getline(in, row)) {
        ++rows;
        const double eps = std::stod(row.substr(0, row.find(',')));
        // Column Re=1 is the fourth (0, 0.1, 0.3, 1).
        std::stringstream cells(row);
        std::string cell;
        for (int k = 0; k < 5; ++k) std::getline(cells, cell, ',');
        EXPECT_NEAR(std::stod(cell), zhang->correction(eps, 1.0), 1e-5 * zhang->correction(eps, 1.0));
    }
    EXPECT_GT(rows, 50);
}
