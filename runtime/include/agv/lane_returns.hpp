#pragma once
// The lane's edges in S_obs, as if they were walls ("virtual walls").
//
// A model learns in aisles whose edges D_edge are walls, so every scan it
// trained on shows them in the sector minima. On a vehicle the lane may be
// lines on the floor, or the open floor of a hall (a route on a map): a scan
// without its edges is one the model never saw, and measured on the public
// warehouse maps the shipped model then succeeds about half as often. So
// each sector's minimum is lowered to the nearest point of the lane's edges
// inside that sector's wedge, seen from the scanner; where the edges are
// real walls the scan shows them already and nothing changes.
//
// Sector-wise rather than beam by beam: S_obs holds sector minima, and the
// free lengths of the tentacles take the edges from the path already.
#include <span>
#include <vector>

#include "agv/geometry.hpp"
#include "agv/laser_scan.hpp"

namespace agv {

// The part of a sector's field of view between two beam directions (body
// frame), counter-clockwise from `from` to `to`, at most 90 degrees wide.
struct SectorWedge {
  int sector = 0;
  Vec2 from, to;
};

// The wedges of `sectors` equal sectors of `laser`'s beams, as StateSpec
// splits them (beam i belongs to sector i * sectors / beams).
std::vector<SectorWedge> sector_wedges(const LaserConfig& laser, int sectors);

// Lowers sector_min[k] (normalized by laser.range_max, as in S_obs) to the
// distance from the scanner to the nearest point of `edges` (body frame)
// inside sector k's wedges. Allocation-free.
void add_lane_to_sectors(const LaserConfig& laser, std::span<const SectorWedge> wedges, std::span<const Segment> edges,
                         std::span<float> sector_min);

}  // namespace agv
