#pragma once
// An occupancy grid in the Nav2 map_server format: a YAML file naming an image
// (PGM, PNG, ...) with its resolution, origin and thresholds. Read as
// map_server reads it (nav2_map_server map_io): a pixel's shade is the mean of
// its colour channels, its occupancy p = (255 - shade) / 255 (shade / 255
// with negate: 1); p > occupied_thresh is occupied, p < free_thresh free,
// anything else unknown. Mode trinary and scale read the same here (scale's
// graded values count as unknown), raw takes pixel values as percentages.
//
// Cell (0, 0) is the lower-left cell, at `origin` (the image's last row):
// world x grows with the column, world y with the row, REP 103.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "agv/status.hpp"
#include "agv/vec2.hpp"

namespace agv::maps {

enum class Cell : std::uint8_t { free = 0, occupied = 1, unknown = 2 };

// Refused beyond this: a map is read whole into memory.
inline constexpr std::int64_t kMaxMapCells = 64'000'000;

struct CellIndex {
  int x = 0, y = 0;
};

class OccupancyMap {
 public:
  // `cells` row by row from the bottom (y = 0) up, width * height of them.
  static Result<OccupancyMap> create(int width, int height, double resolution, Vec2 origin, std::vector<Cell> cells);
  // A map_server YAML file; the image is found relative to it.
  static Result<OccupancyMap> load(const std::string& yaml_path);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }  // [m] per cell
  Vec2 origin() const { return origin_; }            // world position of the lower-left corner of cell (0, 0)
  const std::string& source() const { return source_; }

  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  // Outside the map everything is unknown.
  Cell at(int x, int y) const { return inside(x, y) ? cells_[index(x, y)] : Cell::unknown; }
  // Only free cells can be driven through; unknown counts as an obstacle.
  bool blocked(int x, int y) const { return at(x, y) != Cell::free; }
  CellIndex cell_of(Vec2 p) const;
  Vec2 centre_of(int x, int y) const;

 private:
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x); }

  int width_ = 0, height_ = 0;
  double resolution_ = 0.05;
  Vec2 origin_;
  std::vector<Cell> cells_;
  std::string source_ = "<cells>";
};

}  // namespace agv::maps
