#pragma once
// The results block at the end of every run: what the user ran the scene for, in the terminal, log.txt and
// summary.json "results". From the run's own records: probes.csv (the whole history, a restart's included)
// over the statistics window, the parcels at the end, the config and the mesh.
//   - each pressure drop: mean ± standard error (batch means: the window's samples in 10 equal batches, the
//     standard deviation of the batch means over √10; none below 20 samples) and the standard deviation,
//     against W/A (the parcels' weight over the distributor's area: the inlet patches, else the mesh's
//     downward-facing boundary projected on the horizontal) and, for a drop whose upper tap lies above its
//     lower one, W/A + the gas head ρ_g |g| Δz between the taps;
//   - mean bed height h_p (Jurtz et al. 2020, Eq. 7) ± its standard error and RMS, and the bed voidage
//     1 − V_solids / (A h_p);
//   - U/U_mf: the superficial inlet velocity over Wen & Yu's U_mf of the primary particles, and their terminal
//     velocity (engine/coupling/FluidizationVelocities.hpp);
//   - parcels inserted, exited and lost, the worst gas mass imbalance per step, and every warning.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/graph/CaseParams.hpp"
#include "engine/graph/SimulationState.hpp"
#include "io/SummaryJson.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::io {

// Mean, standard error by batch means (nullopt below 2 × batches samples) and population standard deviation.
struct SampleStatistics {
    long samples = 0;
    double mean = 0.0;
    std::optional<double> standardError;
    double standardDeviation = 0.0;
};
SampleStatistics batchMeanStatistics(const std::vector<double>& samples, int batches = 10);

// The distributor's area: the inlet patches', else the downward-facing boundary projected on z.
double distributorArea(const mesh::Mesh& mesh, const CaseParams& params);
// Area-weighted superficial speed into the domain over the velocity and mass-flow inlets; 0 without one.
double superficialInletVelocity(const mesh::Mesh& mesh, const CaseParams& params);

// Builds summary.json "results" from probes.csv (`probesCsv`), the final state, the config and `warnings`.
nlohmann::json runResults(const CaseParams& params, const mesh::Mesh& mesh, const graph::SimulationState& state,
                          const SummaryJson& summary, const std::filesystem::path& probesCsv,
                          const std::vector<std::string>& warnings);
// The block as text for the terminal and log.txt.
std::string formatRunResults(const nlohmann::json& results);

} // namespace cgdem::io
