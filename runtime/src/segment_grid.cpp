#include "agv/segment_grid.hpp"

#include <algorithm>
#include <cmath>

namespace agv {

std::int64_t SegmentGrid::coord(double v) const {
  // Clamped: a far-away query point lands in an edge cell (then the caller's
  // distance checks decide), never in an undefined conversion.
  return static_cast<std::int64_t>(std::clamp(std::floor(v / cell_), -1e15, 1e15));
}

std::uint64_t SegmentGrid::key(std::int64_t ix, std::int64_t iy) {
  // Two's-complement halves: any int32 coordinate pair maps to one key.
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32) | static_cast<std::uint32_t>(iy);
}

SegmentGrid::SegmentGrid(std::span<const Segment> segments, double cell) : cell_(cell) {
  // A segment is registered in every cell it passes through: it is sampled
  // less than a cell apart, so consecutive samples lie in the same or
  // neighbouring cells, and where they are diagonal neighbours the segment
  // may cross one of the two cells beside both, so both are registered too.
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Segment& s = segments[i];
    const int samples = 1 + static_cast<int>(std::ceil(4.0 * norm(s.b - s.a) / cell_));
    const auto seg = static_cast<std::uint32_t>(i);
    std::int64_t px = coord(s.a.x), py = coord(s.a.y);
    entries_.push_back({key(px, py), seg});
    for (int k = 1; k <= samples; ++k) {
      const Vec2 p = s.a + (static_cast<double>(k) / samples) * (s.b - s.a);
      const std::int64_t ix = coord(p.x), iy = coord(p.y);
      if (ix == px && iy == py) continue;
      entries_.push_back({key(ix, iy), seg});
      if (ix != px && iy != py) entries_.push_back({key(ix, py), seg}), entries_.push_back({key(px, iy), seg});
      px = ix, py = iy;
    }
  }
  const auto less = [](const Entry& a, const Entry& b) { return a.cell != b.cell ? a.cell < b.cell : a.segment < b.segment; };
  std::sort(entries_.begin(), entries_.end(), less);
  entries_.erase(std::unique(entries_.begin(), entries_.end(),
                             [](const Entry& a, const Entry& b) { return a.cell == b.cell && a.segment == b.segment; }),
                 entries_.end());
}

std::span<const SegmentGrid::Entry> SegmentGrid::cell_entries(std::int64_t ix, std::int64_t iy) const {
  const std::uint64_t k = key(ix, iy);
  const auto lo = std::lower_bound(entries_.begin(), entries_.end(), k, [](const Entry& e, std::uint64_t c) { return e.cell < c; });
  auto hi = lo;
  while (hi != entries_.end() && hi->cell == k) ++hi;
  return {lo, hi};
}

void SegmentGrid::near(Vec2 p, double radius, std::vector<std::uint32_t>& out) const {
  const auto first = static_cast<std::ptrdiff_t>(out.size());
  // Segments spanning several cells come up once per cell: the appended part
  // is sorted and de-duplicated at the end, and whenever it fills `out`'s
  // room (so it never needs more room than there are segments).
  const auto compact = [&] {
    std::sort(out.begin() + first, out.end());
    out.erase(std::unique(out.begin() + first, out.end()), out.end());
  };
  const auto add = [&](std::uint32_t segment) {
    if (out.size() == out.capacity()) compact();
    if (out.size() < out.capacity() || std::find(out.begin() + first, out.end(), segment) == out.end()) out.push_back(segment);
  };
  const std::int64_t x0 = coord(p.x - radius), x1 = coord(p.x + radius);
  const std::int64_t y0 = coord(p.y - radius), y1 = coord(p.y + radius);
  // The cells (ix, y0..y1) of one row are consecutive keys on each side of
  // iy = 0 (key() keeps iy's two's-complement bits): one search per part
  // instead of one per cell.
  const auto add_run = [&](std::int64_t ix, std::int64_t lo, std::int64_t hi) {
    if (lo > hi) return;
    const std::uint64_t last = key(ix, hi);
    auto it = std::lower_bound(entries_.begin(), entries_.end(), key(ix, lo), [](const Entry& e, std::uint64_t c) { return e.cell < c; });
    for (; it != entries_.end() && it->cell <= last; ++it) add(it->segment);
  };
  for (std::int64_t ix = x0; ix <= x1; ++ix) {
    add_run(ix, y0, std::min<std::int64_t>(y1, -1));
    add_run(ix, std::max<std::int64_t>(y0, 0), y1);
  }
  compact();
}

}  // namespace agv
