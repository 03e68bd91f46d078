// cgdem's own values for the real-client check (tests/paraview/check_case.py): runs a case with the
// engine alone, without the output layer, to its end time, and writes every published cell and parcel field
// and the parcel positions as JSON. The runs are bitwise reproducible (README: determinism), so these are
// the values `cgdem run` held when it wrote its last snapshot; ParaView must read back exactly them.
//
//   paraview_reference CASE END_TIME OUT.json [SECTION.KEY=VALUE ...]
#include <cmath>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/graph/Simulation.hpp"
#include "io/CaseMesh.hpp"
#include "io/Config.hpp"

int main(int argc, char** argv) try {
    if (argc < 4) {
        std::cerr << "usage: paraview_reference CASE END_TIME OUT.json [SECTION.KEY=VALUE ...]\n";
        return 1;
    }
    std::vector<std::string> overrides(argv + 4, argv + argc);
    cgdem::CaseParams params = cgdem::io::loadConfig(argv[1], overrides);
    params.time.end = std::stod(argv[2]);
    const auto mesh = cgdem::io::loadCaseMesh(params);
    cgdem::graph::Simulation simulation(params, mesh);
    const auto& state = simulation.state();
    // Step by step, as `cgdem run` does.
    const long lastStep = std::llround(params.time.end / simulation.stepping().couplingDt);
    while (state.step < lastStep)
        simulation.run(static_cast<double>(state.step + 1) * simulation.stepping().couplingDt);

    nlohmann::json out;
    out["time"] = state.time;
    auto put = [](nlohmann::json& into, const std::vector<cgdem::graph::SimulationState::OutputField>& fields) {
        for (const auto& field : fields) {
            nlohmann::json values = nlohmann::json::array();
            if (field.real) for (double v : field.real()) values.push_back(v);
            else if (field.integer) for (auto v : field.integer()) values.push_back(v);
            into[field.name] = {{"components", field.components}, {"values", std::move(values)}};
        }
    };
    put(out["cells"], state.cellFields);
    put(out["parcels"], state.parcelFields);
    nlohmann::json positions = nlohmann::json::array();
    if (state.parcelPositions) for (double v : state.parcelPositions()) positions.push_back(v);
    out["parcel_positions"] = std::move(positions);
    out["cells_count"] = mesh->nCells();
    out["points_count"] = mesh->nPoints();

    std::ofstream file(argv[3]);
    file << out.dump() << "\n";
    if (!file) {
        std::cerr << argv[3] << ": cannot write\n";
        return 1;
    }
    return 0;
} catch (const std::exception& error) {
    std::cerr << "paraview_reference: " << error.what() << "\n";
    return 1;
}
