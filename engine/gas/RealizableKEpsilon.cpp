#include "engine/gas/RealizableKEpsilon.hpp"

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "engine/gas/BiCgStab.hpp"
#include "engine/gas/DeterministicSum.hpp"
#include "engine/gas/WallFunctions.hpp"
#include "engine/graph/CheckpointStream.hpp"

namespace cgdem::gas {

namespace realizable {

double strainRate(const Eigen::Matrix3d& g) {
    const Eigen::Matrix3d s = 0.5 * (g + g.transpose());
    return std::sqrt(2.0 * s.cwiseProduct(s).sum());
}

double cmu(const Eigen::Matrix3d& g, double k, double dissipation) {
    const Eigen::Matrix3d s = 0.5 * (g + g.transpose()), w = 0.5 * (g - g.transpose());
    const double ss = s.cwiseProduct(s).sum(), ww = w.cwiseProduct(w).sum();
    const double sTilde = std::sqrt(ss);
    const double invariant = sTilde > 0.0 ? (s * s * s).trace() / (sTilde * sTilde * sTilde) : 0.0;
    // |sqrt(6) W| <= 1 for a trace-free S; the clamp guards round-off and the small divergence of a
    // discrete velocity field.
    const double phi = std::acos(std::clamp(std::sqrt(6.0) * invariant, -1.0, 1.0)) / 3.0;
    const double as = std::sqrt(6.0) * std::cos(phi);
    const double uStar = std::sqrt(ss + ww);
    return 1.0 / (kA0 + as * k * uStar / dissipation);
}

double c1(double eta) { return std::max(0.43, eta / (eta + 5.0)); }

} // namespace realizable

namespace {
namespace ck = graph::checkpoint;

Eigen::Matrix3d gradientOf(const VectorField (&g)[3], Eigen::Index c) {
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i) m.row(i) = g[i].row(c);
    return m;
}

bool isInlet(BoundaryKind kind) { return kind == BoundaryKind::VelocityInlet || kind == BoundaryKind::MassFlowInlet; }

void readField(std::istream& in, double* values, std::size_t size, const char* name) {
    const std::vector<double> stored = ck::readVector<double>(in);
    if (stored.size() != size)
        throw std::runtime_error(std::string("gas turbulence checkpoint: field '") + name + "' has " +
                                 std::to_string(stored.size()) + " values, the mesh needs " + std::to_string(size));
    std::copy(stored.begin(), stored.end(), values);
}
} // namespace

RealizableKEpsilon::RealizableKEpsilon(const mesh::Mesh& mesh, std::shared_ptr<const MatrixPattern> pattern,
                                       const GasSettings& settings, const GasBoundary& boundary)
    : mesh_(mesh), settings_(settings), boundary_(boundary), wallFaces_(mesh.nBoundaryFaces(), 0),
      matrix_(std::move(pattern)) {
    const long nCells = mesh.nCells();
    fields_.k = ScalarField::Zero(nCells);
    fields_.dissipation = ScalarField::Zero(nCells);
    fields_.turbulentViscosity = ScalarField::Zero(nCells);
    fields_.faceViscosity.assign(mesh.nFaces(), settings.viscosity);
    std::vector<char> wallCell(nCells, 0);
    for (mesh::Index b = 0; b < mesh.nBoundaryFaces(); ++b) {
        const mesh::Index f = mesh.nInternalFaces + b;
        if (boundary.of(mesh, f).kind == BoundaryKind::Wall) {
            wallFaces_[b] = 1;
            wallCell[mesh.owner[f]] = 1;
        }
    }
    for (mesh::Index c = 0; c < nCells; ++c)
        if (wallCell[c]) wallCells_.push_back(c);
    wallCell_ = std::move(wallCell);
}

double RealizableKEpsilon::inletK(double speed) const {
    const double fluctuation = settings_.turbulenceIntensity * speed;
    return std::max(1.5 * fluctuation * fluctuation, kMinK);
}

double RealizableKEpsilon::inletDissipation(double k) const {
    return std::max(std::pow(wall::kEquilibriumCmu, 0.75) * k * std::sqrt(k) / settings_.turbulenceLengthScale,
                    kMinDissipation);
}

void RealizableKEpsilon::initialise(const FaceDeltas& deltas, const GasState& gas) {
    const mesh::Mesh& m = mesh_;
    double area = 0.0, flow = 0.0;
    for (mesh::Index b = 0; b < m.nBoundaryFaces(); ++b) {
        const mesh::Index f = m.nInternalFaces + b;
        if (!isInlet(boundary_.of(m, f).kind)) continue;
        const double a = m.faceAreas[f].norm();
        area += a;
        flow += a * gas.boundaryVelocity.row(b).norm();
    }
    const double k = inletK(area > 0.0 ? flow / area : 0.0);
    fields_.k.setConstant(k);
    fields_.dissipation.setConstant(inletDissipation(k));
    updateViscosity(deltas, nullptr);
}

long RealizableKEpsilon::updateViscosity(const FaceDeltas& deltas, const VectorField (*gradients)[3]) {
    const mesh::Mesh& m = mesh_;
    const double rho = settings_.density, mu = settings_.viscosity, cap = kMaxViscosityRatio * mu;
    std::vector<char> capped(m.nCells(), 0);
    parallelFor(m.nCells(), [&](std::int64_t c) {
        const double k = fields_.k[c], e = fields_.dissipation[c];
        // A wall-adjacent cell takes the equilibrium Cmu its wall function assumes: its cell gradient sees
        // the log profile through one point and the zero wall velocity, several times the log-law strain
        // u*/(kappa y), which would lower the realizable Cmu (and mu_t) there by about as much.
        const bool equilibrium = !gradients || wallCell_[c];
        const double cmu = equilibrium ? wall::kEquilibriumCmu : realizable::cmu(gradientOf(*gradients, c), k, e);
        const double viscosity = rho * cmu * k * k / e;
        capped[c] = viscosity > cap;
        fields_.turbulentViscosity[c] = std::min(viscosity, cap);
    });
    const ScalarField& mut = fields_.turbulentViscosity;
    parallelFor(m.nFaces(), [&](std::int64_t face) {
        const mesh::Index f = static_cast<mesh::Index>(face);
        const mesh::Index owner = m.owner[f];
        if (m.isInternal(f)) {
            const double w = m.faceWeights[f];
            fields_.faceViscosity[f] = mu + w * mut[owner] + (1.0 - w) * mut[m.neighbour[f]];
            return;
        }
        const mesh::Index b = f - m.nInternalFaces;
        if (wallFaces_[b]) {
            const double y = std::abs(deltas.delta[f].dot(m.faceAreas[f].normalized()));
            fields_.faceViscosity[f] = wall::standardWallFunction(fields_.k[owner], 0.0, y, rho, mu).effectiveViscosity;
        } else {
            fields_.faceViscosity[f] = mu + mut[owner];
        }
    });
    long count = 0;
    for (char c : capped) count += c;
    return count;
}

void RealizableKEpsilon::assemble(Equation equation, double dt, const FaceDeltas& deltas, const GasState& gas,
                                  const ScalarField& old, const ScalarField& implicitRate, const ScalarField& explicitSource,
                                  ScalarField& rhs) {
    const mesh::Mesh& m = mesh_;
    const double rho = settings_.density, mu = settings_.viscosity;
    const double sigma = equation == Equation::K ? realizable::kSigmaK : realizable::kSigmaDissipation;
    const ScalarField& mut = fields_.turbulentViscosity;
    const mesh::Index nInternal = m.nInternalFaces;
    std::vector<double> ownerRow(nInternal), neighbourRow(nInternal);
    parallelFor(nInternal, [&](std::int64_t f) {
        const double w = m.faceWeights[f];
        const double faceMut = w * mut[m.owner[f]] + (1.0 - w) * mut[m.neighbour[f]];
        const double diffusion = gas.faceVoidage[f] * (mu + faceMut / sigma) * deltas.orthogonal[f];
        const double massFlux = rho * gas.flux[f];
        ownerRow[f] = -diffusion - std::max(-massFlux, 0.0);
        neighbourRow[f] = -diffusion - std::max(massFlux, 0.0);
    });
    matrix_.setOffDiagonal(ownerRow, neighbourRow);
    // eps^n: the gas step has shifted its time levels, so voidageOldOld holds the voidage at the start of it.
    const ScalarField& voidageStart = gas.voidageOldOld;
    parallelFor(m.nCells(), [&](std::int64_t c) {
        const double volume = m.cellVolumes[c];
        const double inertia = rho * voidageStart[c] * volume / dt;
        double diagonal = inertia + gas.voidage[c] * volume * implicitRate[c];
        double source = inertia * old[c] + gas.voidage[c] * volume * explicitSource[c];
        for (mesh::Index j = m.cellFaceOffsets[c]; j < m.cellFaceOffsets[c + 1]; ++j) {
            const mesh::Index f = m.cellFaces[j];
            if (m.isInternal(f)) {
                // Convective form: only the inflow and the diffusion of each face load the diagonal.
                diagonal -= m.owner[f] == c ? ownerRow[f] : neighbourRow[f];
                continue;
            }
            const mesh::Index b = f - nInternal;
            const PatchCondition& condition = boundary_.of(m, f);
            const double massFlux = rho * gas.flux[f];
            const bool inlet = isInlet(condition.kind);
            if (!inlet && condition.kind != BoundaryKind::PressureOutlet) continue;   // walls: zero flux of k, e
            // Inlets fix the face value; an outlet is zero-gradient, its backflow brings the inlet formula.
            double faceValue;
            if (inlet && condition.turbulenceProfile) {
                faceValue = condition.turbulenceProfile(m.faceCentres[f])[equation == Equation::K ? 0 : 1];
            } else {
                const double kFace = inletK(gas.boundaryVelocity.row(b).norm());
                faceValue = equation == Equation::K ? kFace : inletDissipation(kFace);
            }
            double coefficient = std::max(-massFlux, 0.0);
            if (inlet) coefficient += gas.faceVoidage[f] * (mu + mut[c] / sigma) * deltas.orthogonal[f];
            diagonal += coefficient;
            source += coefficient * faceValue;
        }
        matrix_.diagonal[c] = diagonal;
        rhs[c] = source;
    });
}

TurbulenceStepReport RealizableKEpsilon::advance(double dt, const FaceDeltas& deltas, const GasState& gas,
                                                 const VectorField (&gradients)[3]) {
    const mesh::Mesh& m = mesh_;
    const long nCells = m.nCells();
    const double rho = settings_.density, mu = settings_.viscosity, nu = mu / rho;
    TurbulenceStepReport report;
    const ScalarField kOld = fields_.k, dissipationOld = fields_.dissipation;

    // Strain rate, production and the realizable C1 from the values at the start of the turbulence step.
    ScalarField strain(nCells), production(nCells);
    parallelFor(nCells, [&](std::int64_t c) {
        strain[c] = realizable::strainRate(gradientOf(gradients, c));
        // The production limiter of Menter (1994, AIAA J. 32:1598), G_k <= 10 rho e, as Fluent offers it for
        // its k–epsilon models: an impulsive start or a stagnation point (strain without turbulence in
        // equilibrium with it) would otherwise multiply k several times per step through the explicit
        // production; an equilibrium shear layer has G_k = rho e and is untouched.
        production[c] = std::min(fields_.turbulentViscosity[c] * strain[c] * strain[c],
                                 kProductionLimit * rho * fields_.dissipation[c]);
    });
    // Wall-adjacent cells: the wall function's production and dissipation, averaged over the cell's walls.
    std::vector<double> wallDissipation(wallCells_.size());
    parallelFor(static_cast<std::int64_t>(wallCells_.size()), [&](std::int64_t i) {
        const mesh::Index c = wallCells_[i];
        const Vec3 u = gas.velocity.row(c).transpose();
        double g = 0.0, e = 0.0;
        int walls = 0;
        for (mesh::Index j = m.cellFaceOffsets[c]; j < m.cellFaceOffsets[c + 1]; ++j) {
            const mesh::Index f = m.cellFaces[j];
            if (m.isInternal(f) || !wallFaces_[f - m.nInternalFaces]) continue;
            const Vec3 normal = m.faceAreas[f].normalized();
            const double y = std::abs(deltas.delta[f].dot(normal));
            const double tangential = (u - u.dot(normal) * normal).norm();
            const wall::WallCellValues values = wall::standardWallFunction(kOld[c], tangential, y, rho, mu);
            g += values.production;
            e += values.dissipation;
            ++walls;
        }
        production[c] = g / walls;
        wallDissipation[i] = std::max(e / walls, kMinDissipation);
    });

    ScalarField rhs(nCells), x(nCells), implicitRate(nCells), explicitSource(nCells);
    // Dissipation: rho C1 S e explicit, rho C2 e^2 / (k + sqrt(nu e)) implicit in e.
    parallelFor(nCells, [&](std::int64_t c) {
        const double k = kOld[c], e = dissipationOld[c];
        explicitSource[c] = rho * realizable::c1(strain[c] * k / e) * strain[c] * e;
        implicitRate[c] = rho * realizable::kC2 * e / (k + std::sqrt(nu * e));
    });
    assemble(Equation::Dissipation, dt, deltas, gas, dissipationOld, implicitRate, explicitSource, rhs);
    // Fix e in the wall-adjacent cells: eliminate their rows and move their coupling into the neighbours'
    // right-hand sides (row by row, so the elimination is parallel and deterministic).
    std::vector<double> fixedValue(nCells, -1.0);
    for (std::size_t i = 0; i < wallCells_.size(); ++i) fixedValue[wallCells_[i]] = wallDissipation[i];
    const MatrixPattern& pattern = *matrix_.pattern;
    parallelFor(nCells, [&](std::int64_t c) {
        if (fixedValue[c] >= 0.0) {
            for (mesh::Index e = pattern.rowStart[c]; e < pattern.rowStart[c + 1]; ++e) matrix_.offDiagonal[e] = 0.0;
            rhs[c] = matrix_.diagonal[c] * fixedValue[c];
            return;
        }
        for (mesh::Index e = pattern.rowStart[c]; e < pattern.rowStart[c + 1]; ++e) {
            const double value = fixedValue[pattern.column[e]];
            if (value < 0.0) continue;
            rhs[c] -= matrix_.offDiagonal[e] * value;
            matrix_.offDiagonal[e] = 0.0;
        }
    });
    // Both equations: BiCGSTAB from the initial guess in x, then the positivity floor (counted).
    const SolverControl control{1e-9, 500};
    auto solveAndFloor = [&](double floor, int& iterations, long& clipped) {
        const JacobiPreconditioner preconditioner(matrix_);
        const SolveResult result = solveBiCgStab(matrix_, rhs, x, preconditioner, control);
        iterations = result.iterations;
        report.converged = report.converged && result.converged;
        for (long c = 0; c < nCells; ++c) {
            if (!(x[c] >= floor)) { x[c] = floor; ++clipped; }
        }
    };
    x = dissipationOld;
    for (std::size_t i = 0; i < wallCells_.size(); ++i) x[wallCells_[i]] = wallDissipation[i];
    solveAndFloor(kMinDissipation, report.dissipationIterations, report.clippedDissipation);
    for (std::size_t i = 0; i < wallCells_.size(); ++i) x[wallCells_[i]] = wallDissipation[i];
    fields_.dissipation = x;

    // k: production explicit, rho e / k implicit in k with the new e.
    parallelFor(nCells, [&](std::int64_t c) {
        explicitSource[c] = production[c];
        implicitRate[c] = rho * fields_.dissipation[c] / kOld[c];
    });
    assemble(Equation::K, dt, deltas, gas, kOld, implicitRate, explicitSource, rhs);
    x = kOld;
    solveAndFloor(kMinK, report.kIterations, report.clippedK);
    fields_.k = x;
    report.cappedViscosity = updateViscosity(deltas, &gradients);
    return report;
}

void RealizableKEpsilon::saveCheckpoint(std::ostream& out) const {
    auto write = [&out](const double* data, std::size_t size) { ck::writeVector(out, std::vector<double>(data, data + size)); };
    write(fields_.k.data(), fields_.k.size());
    write(fields_.dissipation.data(), fields_.dissipation.size());
    write(fields_.turbulentViscosity.data(), fields_.turbulentViscosity.size());
    ck::writeVector(out, fields_.faceViscosity);
}

void RealizableKEpsilon::loadCheckpoint(std::istream& in) {
    readField(in, fields_.k.data(), fields_.k.size(), "k");
    readField(in, fields_.dissipation.data(), fields_.dissipation.size(), "dissipation");
    readField(in, fields_.turbulentViscosity.data(), fields_.turbulentViscosity.size(), "turbulent_viscosity");
    readField(in, fields_.faceViscosity.data(), fields_.faceViscosity.size(), "face_viscosity");
}

std::size_t RealizableKEpsilon::memoryBytes() const {
    return sizeof(double) * (3 * static_cast<std::size_t>(fields_.k.size()) + fields_.faceViscosity.size()) +
           matrix_.memoryBytes() + wallFaces_.size() + wallCell_.size() + sizeof(mesh::Index) * wallCells_.size();
}

} // namespace cgdem::gas
