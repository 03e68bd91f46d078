#include "engine/gas/TwoLevelAggregation.hpp"

#include <stdexcept>

#include <tbb/parallel_for.h>

namespace cgdem::gas {

TwoLevelAggregation::TwoLevelAggregation(const CellMatrix& matrix, const mesh::CellClusters& aggregates)
    : matrix_(matrix), aggregates_(aggregates), smoother_(matrix), product_(static_cast<std::size_t>(matrix.rows())),
      correction_(static_cast<std::size_t>(matrix.rows())), coarseResidual_(aggregates.clusterCount) {
    const MatrixPattern& p = *matrix.pattern;
    const Index rows = matrix.rows();
    if (static_cast<Index>(aggregates.clusterOfCell.size()) != rows)
        throw std::logic_error("TwoLevelAggregation: aggregates of another mesh");
    // A_c = Pᵀ A P: every entry of row i adds to (agg(i), agg(j)); duplicates are summed in triplet order.
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(static_cast<std::size_t>(rows) + p.column.size());
    for (Index i = 0; i < rows; ++i) {
        const Index row = aggregates.clusterOfCell[i];
        entries.emplace_back(row, row, matrix.diagonal[i]);
        for (Index e = p.rowStart[i]; e < p.rowStart[i + 1]; ++e)
            entries.emplace_back(row, aggregates.clusterOfCell[p.column[e]], matrix.offDiagonal[e]);
    }
    Eigen::SparseMatrix<double> coarse(aggregates.clusterCount, aggregates.clusterCount);
    coarse.setFromTriplets(entries.begin(), entries.end());
    coarse_.compute(coarse);
    if (coarse_.info() != Eigen::Success)
        throw std::runtime_error("TwoLevelAggregation: the coarse pressure matrix is not positive definite");
}

void TwoLevelAggregation::apply(const double* residual, double* result) const {
    const Index rows = matrix_.rows();
    const mesh::CellClusters& agg = aggregates_;
    const auto smoothResidual = [&](const double* z) {   // product_ = r − A z
        matrix_.multiply(z, product_.data());
        tbb::parallel_for(Index(0), rows, [&](Index c) { product_[c] = residual[c] - product_[c]; });
    };
    smoother_.apply(residual, result);
    smoothResidual(result);
    tbb::parallel_for(Index(0), agg.clusterCount, [&](Index k) {
        double sum = 0.0;
        for (Index m = agg.memberOffsets[k]; m < agg.memberOffsets[k + 1]; ++m) sum += product_[agg.members[m]];
        coarseResidual_[k] = sum;
    });
    const Eigen::VectorXd coarseCorrection = coarse_.solve(coarseResidual_);
    tbb::parallel_for(Index(0), rows, [&](Index c) { result[c] += coarseCorrection[agg.clusterOfCell[c]]; });
    smoothResidual(result);
    smoother_.apply(product_.data(), correction_.data());
    tbb::parallel_for(Index(0), rows, [&](Index c) { result[c] += correction_[c]; });
}

} // namespace cgdem::gas
