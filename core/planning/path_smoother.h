#ifndef MIRAGE_CORE_PLANNING_PATH_SMOOTHER_H_
#define MIRAGE_CORE_PLANNING_PATH_SMOOTHER_H_

#include <limits>
#include <vector>

#include "core/geometry/pose.h"

namespace mirage::planning {

// Resamples a polyline every 'spacing' metres of arc length (the first and last points kept).
// With 'max_length', only the first max_length metres of arc: the points stop there (the
// last one at most one spacing further), so the output has at most max_length / spacing + 2
// points however long or far-flung the input is.
std::vector<geometry::Vec2> ResamplePath(
    const std::vector<geometry::Vec2>& path, double spacing,
    double max_length = std::numeric_limits<double>::infinity());

// Savitzky-Golay smoothing of x and y along a path of evenly spaced points: each point becomes
// the value at its position of the least-squares polynomial of degree 'order' through the
// 'window' points around it (the first and last window/2 points use the first and last full
// window, as scipy's mode="interp" does). 'window' must be odd and > order; a path shorter
// than the window uses the largest odd window that fits, and one of order + 1 points or fewer
// is returned unchanged.
std::vector<geometry::Vec2> SavitzkyGolay(const std::vector<geometry::Vec2>& path, int window,
                                          int order);

}  // namespace mirage::planning

#endif  // MIRAGE_CORE_PLANNING_PATH_SMOOTHER_H_
