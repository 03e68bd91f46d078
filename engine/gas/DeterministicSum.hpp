#pragma once
// Parallel sums whose result does not depend on the number of threads: the range is cut into blocks of a
// fixed size, each block is summed in index order (blocks in parallel), then the block sums are added in
// block order (so 1 and 2 threads give bitwise identical fields).
#include <algorithm>
#include <cstdint>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace cgdem::gas {

inline constexpr std::int64_t kSumBlock = 4096;

// Sum of term(i) for i in [0, n).
template <class Term>
double deterministicSum(std::int64_t n, const Term& term) {
    if (n <= 0) return 0.0;
    const std::int64_t blocks = (n + kSumBlock - 1) / kSumBlock;
    if (blocks == 1) {
        double sum = 0.0;
        for (std::int64_t i = 0; i < n; ++i) sum += term(i);
        return sum;
    }
    std::vector<double> partial(static_cast<std::size_t>(blocks), 0.0);
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, blocks), [&](const tbb::blocked_range<std::int64_t>& range) {
        for (std::int64_t b = range.begin(); b < range.end(); ++b) {
            const std::int64_t end = std::min(n, (b + 1) * kSumBlock);
            double sum = 0.0;
            for (std::int64_t i = b * kSumBlock; i < end; ++i) sum += term(i);
            partial[static_cast<std::size_t>(b)] = sum;
        }
    });
    double total = 0.0;
    for (double s : partial) total += s;
    return total;
}

// Parallel loop over [0, n): each index is independent, so any partition gives the same result.
template <class Body>
void parallelFor(std::int64_t n, const Body& body) {
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 1024), [&](const tbb::blocked_range<std::int64_t>& range) {
        for (std::int64_t i = range.begin(); i < range.end(); ++i) body(i);
    });
}

} // namespace cgdem::gas
