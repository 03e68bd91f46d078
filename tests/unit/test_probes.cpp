// Probes and statistics: h_p of known parcel arrangements is exact (Jurtz Eq. 7); probes.csv and
// summary.json agree with values recomputed from the VTK files the same run wrote (read back with VTK's
// XML readers); a probe outside the mesh is refused by name.
#include "TestFolder.hpp"
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include "RunTestEffect.hpp"
#include "io/CaseRun.hpp"
#include "io/Config.hpp"
#include "io/Probes.hpp"
#include "io/PvdSeries.hpp"
#include "io/SummaryJson.hpp"
#include "mesh/InputError.hpp"

using namespace cgdem;
namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace {


struct Csv {
    std::vector<std::string> header;
    std::vector<std::vector<double>> rows;
    int column(const std::string& name) const {
        for (std::size_t c = 0; c < header.size(); ++c) if (header[c] == name) return static_cast<int>(c);
        ADD_FAILURE() << "no column " << name;
        return 0;
    }
};

Csv readCsv(const fs::path& path) {
    Csv csv;
    std::ifstream in(path);
    std::string line;
    auto split = [](const std::string& text) {
        std::vector<std::string> out;
        std::stringstream s(text);
        for (std::string item; std::getline(s, item, ',');) out.push_back(item);
        return out;
    };
    std::getline(in, line);
    csv.header = split(line);
    while (std::getline(in, line)) {
        std::vector<double> row;
        for (const auto& item : split(line)) row.push_back(std::stod(item));
        csv.rows.push_back(row);
    }
    return csv;
}

std::vector<double> realArray(vtkDataArray* array) {
    std::vector<double> out;
    for (vtkIdType i = 0; i < array->GetNumberOfTuples(); ++i)
        for (int c = 0; c < array->GetNumberOfComponents(); ++c) out.push_back(array->GetComponent(i, c));
    return out;
}

} // namespace

TEST(BedHeight, UniformColumnOfEqualParcelsGivesItsHeight) {
    // n equal parcels with centres at the middles of n equal layers of a bed 0 <= z <= H: mean centre H/2.
    const double height = 0.15;
    const int layers = 8;
    std::vector<double> positions, diameters;
    for (int k = 0; k < layers; ++k)
        for (int j = 0; j < 4; ++j) {
            positions.insert(positions.end(), {0.01 * j, 0.02, (k + 0.5) * height / layers});
            diameters.push_back(0.002);
        }
    EXPECT_NEAR(io::meanBedHeight(positions, diameters, 0.0), height, 1e-15);
    // The same bed on a distributor at z = 0.3: the height is measured from the bottom.
    for (std::size_t i = 2; i < positions.size(); i += 3) positions[i] += 0.3;
    EXPECT_NEAR(io::meanBedHeight(positions, diameters, 0.3), height, 1e-14);
}

TEST(BedHeight, VolumeWeightsOfUnequalParcels) {
    // A parcel of diameter 2 d weighs 8 times one of diameter d: h = 2 (8 z1 + z2) / 9.
    const std::vector<double> positions{0, 0, 0.04, 0, 0, 0.13};
    const std::vector<double> diameters{0.002, 0.001};
    EXPECT_DOUBLE_EQ(io::meanBedHeight(positions, diameters, 0.0), 2.0 * (8.0 * 0.04 + 0.13) / 9.0);
    EXPECT_EQ(io::meanBedHeight({}, {}, 0.0), 0.0);
}

TEST(KineticEnergy, SumOfHalfMassTimesSpeedSquared) {
    const std::vector<double> velocities{1, 2, 2, 0, 0, -0.5};
    const std::vector<double> masses{0.1, 2.0};
    EXPECT_DOUBLE_EQ(io::totalKineticEnergy(velocities, masses), 0.5 * 0.1 * 9.0 + 0.5 * 2.0 * 0.25);
}

TEST(Probes, CsvAndSummaryAgreeWithTheWrittenVtkFiles) {
    const fs::path folder = runtest::writeTestCase(cgdem::test::testFolder() / "agree",
        "[output]\nvtk_interval = 0.001\nstatistics_from = 0.008\n\n"
        "[[output.probe]]\nname = \"low\"\npoint = [0.01, 0.04, 0.03]\n\n"
        "[[output.probe]]\nname = \"high\"\npoint = [0.03, 0.01, 0.17]\n\n"
        "[[output.pressure_drop]]\nname = \"bed\"\nfrom = \"low\"\nto = \"high\"\n");
    const CaseParams params = io::loadConfig(folder);
    const auto registry = runtest::testRegistry();
    io::RunOptions options;
    options.quiet = true;
    options.outDir = cgdem::test::testFolder() / "agree" / "out";
    options.registry = &registry;
    fs::remove_all(options.outDir);
    io::runCase(params, options);

    const Csv csv = readCsv(options.outDir / "probes.csv");
    ASSERT_THAT(csv.header, ::testing::ElementsAre("time_s", "low_pa", "high_pa", "bed_pa", "bed_height_m", "kinetic_energy_j", "min_voidage"));
    ASSERT_EQ(csv.rows.size(), 21u);   // t = 0 and 20 steps of 1 ms

    const auto series = io::PvdSeries::load(options.outDir / "case.pvd");
    std::map<double, std::string> gasFiles, parcelFiles;
    for (const auto& e : series.entries()) (e.part == "gas" ? gasFiles : parcelFiles)[e.time_s] = e.file;
    ASSERT_EQ(gasFiles.size(), 21u);
    std::vector<double> profileSum;
    std::vector<double> profileZ;
    int windowSamples = 0;
    for (const auto& row : csv.rows) {
        const double time = row[0];
        ASSERT_TRUE(gasFiles.count(time)) << time;
        auto gasReader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
        gasReader->SetFileName((options.outDir / gasFiles[time]).c_str());
        gasReader->Update();
        vtkUnstructuredGrid* grid = gasReader->GetOutput();
        const auto pressure = realArray(grid->GetCellData()->GetArray("pressure"));
        const auto voidage = realArray(grid->GetCellData()->GetArray("voidage"));
        // The cell of each probe from the cells' own bounds in the file (the box cells are axis-aligned).
        auto cellAt = [&](double x, double y, double z) {
            for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
                double b[6];
                grid->GetCellBounds(c, b);
                if (x > b[0] && x < b[1] && y > b[2] && y < b[3] && z > b[4] && z < b[5]) return c;
            }
            return vtkIdType(-1);
        };
        const vtkIdType low = cellAt(0.01, 0.04, 0.03), high = cellAt(0.03, 0.01, 0.17);
        ASSERT_GE(low, 0);
        ASSERT_GE(high, 0);
        EXPECT_EQ(row[1], pressure[low]);
        EXPECT_EQ(row[2], pressure[high]);
        EXPECT_EQ(row[3], pressure[low] - pressure[high]);
        EXPECT_EQ(row[6], *std::min_element(voidage.begin(), voidage.end()));

        auto parcelReader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
        parcelReader->SetFileName((options.outDir / parcelFiles[time]).c_str());
        parcelReader->Update();
        vtkPolyData* parcels = parcelReader->GetOutput();
        const auto d = realArray(parcels->GetPointData()->GetArray("diameter"));
        const auto v = realArray(parcels->GetPointData()->GetArray("velocity"));
        const auto m = realArray(parcels->GetPointData()->GetArray("mass"));
        double weighted = 0.0, volume = 0.0, energy = 0.0;
        for (vtkIdType i = 0; i < parcels->GetNumberOfPoints(); ++i) {
            double x[3];
            parcels->GetPoint(i, x);
            const double vol = std::numbers::pi / 6.0 * std::pow(d[i], 3);
            weighted += vol * x[2];   // the demo box's bottom is z = 0
            volume += vol;
            energy += 0.5 * m[i] * (v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2]);
        }
        EXPECT_NEAR(row[4], 2.0 * weighted / volume, 1e-12 * row[4]);
        EXPECT_NEAR(row[5], energy, 1e-12 * energy);

        if (time >= 0.008 - 1e-12) {
            // Axial profile at the mesh's resolution (8 slices of 25 mm), equal hexahedra: a plain mean per slice.
            std::vector<double> sum(8, 0.0), count(8, 0.0);
            for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
                double b[6];
                grid->GetCellBounds(c, b);
                const int slice = static_cast<int>((0.5 * (b[4] + b[5])) / 0.025);
                sum[slice] += voidage[c];
                count[slice] += 1.0;
            }
            if (profileSum.empty()) profileSum.assign(8, 0.0);
            for (int k = 0; k < 8; ++k) profileSum[k] += sum[k] / count[k];
            ++windowSamples;
        }
    }

    // Statistics over the window from the csv rows (two-pass mean and RMS, Eqs. 8-9).
    const auto summary = io::SummaryJson::read(options.outDir / "summary.json");
    auto meanAndRms = [&](int column) {
        double mean = 0.0;
        int n = 0;
        for (const auto& row : csv.rows) if (row[0] >= 0.008 - 1e-12) mean += row[column], ++n;
        mean /= n;
        double squares = 0.0;
        for (const auto& row : csv.rows) if (row[0] >= 0.008 - 1e-12) squares += (row[column] - mean) * (row[column] - mean);
        return std::pair{mean, std::sqrt(squares / n)};
    };
    EXPECT_EQ(windowSamples, 13);   // t = 8, 9, ..., 20 ms
    EXPECT_EQ(summary.at("statistics.samples").get<int>(), 13);
    const auto [hMean, hRms] = meanAndRms(4);
    EXPECT_NEAR(summary.at("bed.mean_height_m").get<double>(), hMean, 1e-12 * hMean);
    EXPECT_NEAR(summary.at("bed.rms_height_m").get<double>(), hRms, 1e-9 * hRms);
    EXPECT_GT(hRms, 0.0);
    for (const auto& [name, column] : {std::pair{"low", 1}, std::pair{"high", 2}, std::pair{"bed", 3}}) {
        const auto [mean, rms] = meanAndRms(column);
        EXPECT_NEAR(summary.at("pressure").at(name).at("mean_pa").get<double>(), mean, 1e-12 * std::abs(mean)) << name;
        EXPECT_NEAR(summary.at("pressure").at(name).at("std_pa").get<double>(), rms, 1e-9 * rms + 1e-12) << name;
    }
    const auto z = summary.at("voidage_profile.z_m"), eps = summary.at("voidage_profile.voidage");
    ASSERT_EQ(z.size(), 8u);
    for (int k = 0; k < 8; ++k) {
        EXPECT_NEAR(z[k].get<double>(), 0.0125 + 0.025 * k, 1e-12);
        EXPECT_NEAR(eps[k].get<double>(), profileSum[k] / windowSamples, 1e-12);
    }
    double lowest = 1.0;
    for (const auto& row : csv.rows) lowest = std::min(lowest, row[6]);
    EXPECT_EQ(summary.at("health.min_voidage").get<double>(), lowest);
    EXPECT_FALSE(summary.at("health.nan").get<bool>());
    EXPECT_EQ(summary.at("bed.window_s")[1].get<double>(), 0.02);
}

TEST(Probes, ProbeIntervalThinsTheRows) {
    const fs::path folder = runtest::writeTestCase(cgdem::test::testFolder() / "interval", "[output]\nvtk_interval = 0\nprobe_interval = 0.005\n");
    const auto registry = runtest::testRegistry();
    io::RunOptions options;
    options.quiet = true;
    options.outDir = folder / "out";
    options.registry = &registry;
    io::runCase(io::loadConfig(folder), options);
    const Csv csv = readCsv(options.outDir / "probes.csv");
    ASSERT_EQ(csv.rows.size(), 5u);
    for (int k = 0; k < 5; ++k) EXPECT_NEAR(csv.rows[k][0], 0.005 * k, 1e-12);
}

TEST(Probes, ProbeOutsideTheMeshIsRefusedByName) {
    const fs::path folder = runtest::writeTestCase(cgdem::test::testFolder() / "outside",
        "[[output.probe]]\nname = \"tap7\"\npoint = [0.02, 0.02, 0.5]\n");
    const auto registry = runtest::testRegistry();
    io::RunOptions options;
    options.quiet = true;
    options.outDir = folder / "out";
    options.registry = &registry;
    EXPECT_THAT([&] { io::runCase(io::loadConfig(folder), options); },
                ::testing::ThrowsMessage<InputError>(HasSubstr("output.probe 'tap7' at [0.02, 0.02, 0.5]: outside the mesh")));
}
