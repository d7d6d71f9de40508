#ifndef MIRAGE_TESTS_SUPPORT_SWEPT_HULLS_H_
#define MIRAGE_TESTS_SUPPORT_SWEPT_HULLS_H_

#include <vector>

#include "core/geometry/pose.h"
#include "core/hallucination/swept_footprint.h"

namespace mirage::testing {

// A convex polygon, vertices counter-clockwise.
struct ConvexPolygon {
  std::vector<geometry::Vec2> vertices;
  // True when 'p' is within 'tolerance' metres outside the polygon (negative: deeper inside).
  bool Contains(geometry::Vec2 p, double tolerance = 0.0) const;
};

// The reference region the caster promises to cast against: the union of the convex hulls of
// every two successive footprint placements (the continuous sweep between them), computed
// independently of the caster for brute-force checks.
class SweptHulls {
 public:
  explicit SweptHulls(const hallucination::SweptFootprint& swept);
  bool Contains(geometry::Vec2 p, double tolerance = 0.0) const;

 private:
  std::vector<ConvexPolygon> hulls_;
  std::vector<geometry::Vec2> centres_;
  std::vector<double> radii_;
};

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_SWEPT_HULLS_H_
