#ifndef MIRAGE_TESTS_SUPPORT_CSPACE_SEARCH_H_
#define MIRAGE_TESTS_SUPPORT_CSPACE_SEARCH_H_

#include <cstdint>
#include <vector>

#include "core/geometry/pose.h"
#include "core/geometry/shapes.h"
#include "core/hallucination/swept_footprint.h"

namespace mirage::testing {

// A fine square grid over a rectangle of the workspace, for checking optimality claims with a
// shortest-path search in the C-space of a disc robot. Cells are first marked as workspace
// obstacles; Inflate() then turns them into C-space (a cell is free when its centre is at
// least 'radius' from every obstacle cell centre, by an exact Euclidean distance transform);
// the grid's border counts as obstacle.
class CSpaceGrid {
 public:
  CSpaceGrid(geometry::Vec2 min, geometry::Vec2 max, double resolution);

  // Workspace obstacles.
  void AddSegment(const geometry::Segment& s);
  void AddCircle(const geometry::Circle& c);
  void AddPoint(geometry::Vec2 p);
  // Every cell whose centre lies outside the swept footprint.
  void AddOutside(const hallucination::SweptFootprint& swept);

  // Computes the C-space of a disc of 'radius'.
  void Inflate(double radius);
  bool FreeAt(geometry::Vec2 p) const;

  // Length (metres) of the shortest path between the cells of 'from' and 'to' through free
  // C-space cells, using 32 move directions (so lengths are within about 1% of any-angle
  // lengths) with every move's straight line checked free; infinity when there is none.
  double ShortestPath(geometry::Vec2 from, geometry::Vec2 to) const;

 private:
  int Index(int ix, int iy) const { return iy * nx_ + ix; }
  bool Cell(geometry::Vec2 p, int* ix, int* iy) const;
  void Mark(geometry::Vec2 p);
  geometry::Vec2 Centre(int ix, int iy) const;

  geometry::Vec2 min_;
  double resolution_;
  int nx_, ny_;
  std::vector<uint8_t> obstacle_;
  std::vector<uint8_t> free_;
};

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_CSPACE_SEARCH_H_
