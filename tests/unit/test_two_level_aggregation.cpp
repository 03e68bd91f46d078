// The two-level aggregation preconditioner (engine/gas/TwoLevelAggregation.hpp) on the pressure-like
// Laplacian of a box of hexahedra with a fixed value on one side: it is a symmetric operator (so it may
// precondition CG), CG with it reaches the solution of CG with the incomplete Cholesky, and in fewer
// iterations by a factor that grows with the mesh (the coarse level removes the smooth error): measured
// 38 → 21 at 12³ and 82 → 27 at 24³ cells with a 1000-fold coefficient jump.
#include <gtest/gtest.h>

#include <random>

#include <tbb/global_control.h>

#include "engine/gas/BlockIncompleteCholesky.hpp"
#include "engine/gas/ConjugateGradient.hpp"
#include "engine/gas/TwoLevelAggregation.hpp"
#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"

using namespace cgdem;

namespace {
struct Laplacian {
    mesh::Mesh mesh;
    std::shared_ptr<const gas::MatrixPattern> pattern;
    gas::CellMatrix matrix;
    explicit Laplacian(int n, mesh::CellType type = mesh::CellType::Hexa)
        : mesh(build(n, type)), pattern(gas::MatrixPattern::fromMesh(mesh)), matrix(pattern) {
        std::vector<double> coefficient(static_cast<std::size_t>(mesh.nInternalFaces));
        matrix.diagonal.setZero();
        for (mesh::Index f = 0; f < mesh.nInternalFaces; ++f) {
            const double k = mesh.faceAreas[f].norm() / (mesh.cellCentres[mesh.neighbour[f]] - mesh.cellCentres[mesh.owner[f]]).norm();
            // A coefficient jumping by 1e3 across x = 0.5 (a dense bed under a freeboard) is the hard case.
            const double jump = mesh.faceCentres[f].x() < 0.5 ? 1.0 : 1e-3;
            coefficient[static_cast<std::size_t>(f)] = -k * jump;
            matrix.diagonal[mesh.owner[f]] += k * jump;
            matrix.diagonal[mesh.neighbour[f]] += k * jump;
        }
        matrix.setOffDiagonal(coefficient, coefficient);
        for (mesh::Index b = 0; b < mesh.nBoundaryFaces(); ++b) {   // fixed value on the z+ side
            const mesh::Index f = mesh.nInternalFaces + b;
            if (mesh.faceCentres[f].z() > 1.0 - 1e-9) matrix.diagonal[mesh.owner[f]] += 2.0 * mesh.faceAreas[f].norm() * n;
        }
    }
    static mesh::Mesh build(int n, mesh::CellType type) {
        mesh::BoxSpec spec;
        spec.cells = {n, n, n};
        spec.type = type;
        return mesh::buildMesh(mesh::makeBoxMesh(spec));
    }
};

gas::ScalarField randomField(mesh::Index n, unsigned seed) {
    std::mt19937 generator(seed);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    gas::ScalarField v(n);
    for (mesh::Index i = 0; i < n; ++i) v[i] = uniform(generator);
    return v;
}
} // namespace

TEST(TwoLevelAggregation, IsASymmetricOperator) {
    for (const mesh::CellType type : {mesh::CellType::Hexa, mesh::CellType::Tetra}) {
        const Laplacian system(8, type);
        const mesh::CellClusters aggregates = mesh::makeCellClusters(system.mesh, mesh::ClusterCellCount{27});
        const gas::TwoLevelAggregation preconditioner(system.matrix, aggregates);
        const gas::ScalarField x = randomField(system.matrix.rows(), 1), y = randomField(system.matrix.rows(), 2);
        gas::ScalarField mx(x.size()), my(y.size());
        preconditioner.apply(x.data(), mx.data());
        preconditioner.apply(y.data(), my.data());
        EXPECT_NEAR(y.dot(mx), x.dot(my), 1e-11 * std::abs(y.dot(mx))) << "cell type " << static_cast<int>(type);
        EXPECT_GT(x.dot(mx), 0.0) << "positive";
    }
}

TEST(TwoLevelAggregation, SameSolutionInFewerIterationsThanIncompleteCholesky) {
    double previousRatio = 0.0;
    for (const int n : {12, 24}) {
        const Laplacian system(n);
        const mesh::CellClusters aggregates = mesh::makeCellClusters(system.mesh, mesh::ClusterCellCount{64});
        const gas::ScalarField rhs = randomField(system.matrix.rows(), 3);
        const gas::SolverControl control{1e-10, 5000};
        gas::ScalarField withDic = gas::ScalarField::Zero(rhs.size()), withTwoLevel = withDic;
        const gas::SolveResult dic = gas::solveConjugateGradient(system.matrix, rhs, withDic, gas::BlockIncompleteCholesky(system.matrix), control);
        const gas::SolveResult twoLevel =
            gas::solveConjugateGradient(system.matrix, rhs, withTwoLevel, gas::TwoLevelAggregation(system.matrix, aggregates), control);
        ASSERT_TRUE(dic.converged && twoLevel.converged);
        EXPECT_LT((withDic - withTwoLevel).norm(), 1e-8 * withDic.norm()) << n;
        std::printf("%d^3 cells: CG iterations %d with DIC, %d with the two-level cycle\n", n, dic.iterations, twoLevel.iterations);
        EXPECT_LT(twoLevel.iterations, dic.iterations) << n;
        const double ratio = static_cast<double>(dic.iterations) / std::max(twoLevel.iterations, 1);
        EXPECT_GT(ratio, previousRatio) << "the advantage grows with the mesh";
        previousRatio = ratio;
    }
    EXPECT_GT(previousRatio, 2.0) << "at 24^3 cells";
}

TEST(TwoLevelAggregation, BitwiseIndependentOfTheThreadCount) {
    const Laplacian system(16);
    const mesh::CellClusters aggregates = mesh::makeCellClusters(system.mesh, mesh::ClusterCellCount{64});
    const gas::ScalarField x = randomField(system.matrix.rows(), 4);
    const auto applyWith = [&](int threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        const gas::TwoLevelAggregation preconditioner(system.matrix, aggregates);
        gas::ScalarField out(x.size());
        preconditioner.apply(x.data(), out.data());
        return out;
    };
    const gas::ScalarField one = applyWith(1), two = applyWith(2);
    for (mesh::Index i = 0; i < x.size(); ++i) ASSERT_EQ(one[i], two[i]) << "cell " << i;
}
