#ifndef MIRAGE_CORE_COMMON_PERCENTILE_H_
#define MIRAGE_CORE_COMMON_PERCENTILE_H_

#include <vector>

namespace mirage::common {

// The nearest-rank percentile 'p' (in (0, 100]; smaller p gives the smallest value) of
// 'values', which it reorders (O(n): a partial sort); 0 when empty. The one definition every
// report uses: evaluation compute times, the load generator, the benchmarks.
double Percentile(std::vector<double>* values, double p);

}  // namespace mirage::common

#endif  // MIRAGE_CORE_COMMON_PERCENTILE_H_
