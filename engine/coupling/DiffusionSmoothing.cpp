#include "engine/coupling/DiffusionSmoothing.hpp"

#include <stdexcept>

#include "mesh/InputError.hpp"

namespace cgdem::coupling {

DiffusionSmoothing::DiffusionSmoothing(const mesh::Mesh& mesh, double bandwidth) : mesh_(mesh), bandwidth_(bandwidth) {
    if (!(bandwidth > 0.0)) throw InputError("coupling.bandwidth: expected a positive bandwidth [m]");
    // T = 1 pseudo-second, D = b² / (4 T).
    const double diffusivity = bandwidth * bandwidth / 4.0;
    const double step = 1.0 / kPseudoSteps;
    const mesh::Index n = mesh.nCells();
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(n + 4 * mesh.nInternalFaces);
    massOverStep_.resize(n);
    for (mesh::Index c = 0; c < n; ++c) {
        massOverStep_[c] = mesh.cellVolumes[c] / step;
        entries.emplace_back(c, c, massOverStep_[c]);
    }
    for (mesh::Index f = 0; f < mesh.nInternalFaces; ++f) {
        const mesh::Index a = mesh.owner[f], b = mesh.neighbour[f];
        const double coefficient =
            diffusivity * mesh.faceAreas[f].norm() / (mesh.cellCentres[b] - mesh.cellCentres[a]).norm();
        entries.emplace_back(a, a, coefficient);
        entries.emplace_back(b, b, coefficient);
        entries.emplace_back(a, b, -coefficient);
        entries.emplace_back(b, a, -coefficient);
    }
    Eigen::SparseMatrix<double> matrix(n, n);
    matrix.setFromTriplets(entries.begin(), entries.end());
    factor_.compute(matrix);
    if (factor_.info() != Eigen::Success) throw std::runtime_error("diffusion smoothing: factorisation failed");
}

void DiffusionSmoothing::smooth(std::vector<double>& solids) const {
    const mesh::Index n = mesh_.nCells();
    double before = 0.0;
    for (double s : solids) before += s;
    if (before == 0.0) return;
    Eigen::VectorXd phi(n), rhs(n);
    for (mesh::Index c = 0; c < n; ++c) phi[c] = solids[c] / mesh_.cellVolumes[c];
    for (int s = 0; s < kPseudoSteps; ++s) {
        for (mesh::Index c = 0; c < n; ++c) rhs[c] = massOverStep_[c] * phi[c];
        phi = factor_.solve(rhs);
    }
    double after = 0.0;
    for (mesh::Index c = 0; c < n; ++c) { solids[c] = phi[c] * mesh_.cellVolumes[c]; after += solids[c]; }
    const double ratio = before / after;
    for (double& s : solids) s *= ratio;
}

} // namespace cgdem::coupling
