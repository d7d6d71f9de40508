#include "core/common/percentile.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace mirage::common {

double Percentile(std::vector<double>* values, double p) {
  if (values->empty()) return 0.0;
  const size_t n = values->size();
  const double rank = std::ceil(p / 100.0 * static_cast<double>(n));
  const size_t k = rank < 1.0 ? 1 : std::min(n, static_cast<size_t>(rank));
  std::nth_element(values->begin(), values->begin() + static_cast<std::ptrdiff_t>(k - 1),
                   values->end());
  return (*values)[k - 1];
}

}  // namespace mirage::common
