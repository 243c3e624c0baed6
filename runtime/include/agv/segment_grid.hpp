#pragma once
// A uniform grid over line segments (the path's centreline, the aisle walls),
// so that "which segments are near the AGV" costs what the surroundings hold,
// not what the whole route holds: a 2000 m route answers like a 20 m one.
//
// Built once with the path (this allocates); queries are allocation-free as
// long as the caller's output vector has room (capacity >= segment count).
// Only occupied cells are stored, as sorted (cell, segment) pairs, so a long
// diagonal route costs memory along its length, not its bounding box.
#include <cstdint>
#include <span>
#include <vector>

#include "agv/geometry.hpp"

namespace agv {

class SegmentGrid {
 public:
  SegmentGrid() = default;
  SegmentGrid(std::span<const Segment> segments, double cell);

  double cell() const { return cell_; }
  // Every segment that comes within `radius` of `p` (and maybe some a little
  // further), each once, in increasing index order, appended to `out`.
  void near(Vec2 p, double radius, std::vector<std::uint32_t>& out) const;
  // Calls f(index) for the segments in the cells at Chebyshev ring `ring`
  // around the cell of `p` (ring 0: that cell), a segment possibly more than
  // once. Every point of a cell in ring k + 1 or further is at least
  // k * cell() from `p`: a nearest-segment search may stop there.
  template <class F>
  void for_each_in_ring(Vec2 p, int ring, F&& f) const {
    const std::int64_t cx = coord(p.x), cy = coord(p.y), r = ring;
    const auto visit = [&](std::int64_t ix, std::int64_t iy) {
      for (const Entry& e : cell_entries(ix, iy)) f(e.segment);
    };
    if (r == 0) return visit(cx, cy);
    for (std::int64_t d = -r; d <= r; ++d) visit(cx + d, cy - r), visit(cx + d, cy + r);
    for (std::int64_t d = -r + 1; d <= r - 1; ++d) visit(cx - r, cy + d), visit(cx + r, cy + d);
  }

 private:
  struct Entry {
    std::uint64_t cell;
    std::uint32_t segment;
  };
  std::int64_t coord(double v) const;
  static std::uint64_t key(std::int64_t ix, std::int64_t iy);
  std::span<const Entry> cell_entries(std::int64_t ix, std::int64_t iy) const;

  double cell_ = 1.0;
  std::vector<Entry> entries_;  // sorted by cell, then segment
};

}  // namespace agv
