#pragma once
// A map as the simulator meets it: the outlines of everything that is not
// free (occupied and unknown cells, and the map's border) as wall segments
// for the laser and for collisions, indexed so that "walls near the AGV"
// costs what is near; and the clearance of every cell (distance to the
// nearest non-free cell) for route planning and for placing things.
//
// Outlines run through the centres of the outermost blocked cells,
// simplified to within `outline_tolerance` cells (OpenCV findContours +
// approxPolyDP): the free space is overstated by at most one cell.
#include <memory>
#include <span>
#include <vector>

#include "agv/geometry.hpp"
#include "agv/segment_grid.hpp"
#include "maps/occupancy_map.hpp"

namespace agv::maps {

class MapWorld {
 public:
  static Result<std::shared_ptr<const MapWorld>> create(OccupancyMap map, double outline_tolerance = 0.7);
  static Result<std::shared_ptr<const MapWorld>> load(const std::string& yaml_path);

  const OccupancyMap& map() const { return map_; }
  std::span<const Segment> walls() const { return walls_; }
  // Indices into walls() of those within `radius` of `p` (maybe a few more),
  // ascending, appended to `out`.
  void walls_near(Vec2 p, double radius, std::vector<std::uint32_t>& out) const { grid_.near(p, radius, out); }
  // Distance [m] from the centre of the cell holding `p` to the nearest
  // blocked cell's centre; 0 on a blocked cell or outside the map.
  double clearance(Vec2 p) const;
  double clearance_at(int x, int y) const;

 private:
  MapWorld() = default;
  OccupancyMap map_;
  std::vector<Segment> walls_;
  SegmentGrid grid_;
  std::vector<float> clearance_;  // per cell [m], row by row from the bottom
};

}  // namespace agv::maps
