#include "maps/map_world.hpp"

#include <opencv2/imgproc.hpp>

namespace agv::maps {
namespace {

constexpr double kWallCell = 2.0;  // [m] grid cell of the wall index

// 255 where the map is blocked, image orientation (row 0 = highest y), with a
// one-cell blocked border: the map's edge is a wall.
cv::Mat blocked_mask(const OccupancyMap& map) {
  cv::Mat mask(map.height() + 2, map.width() + 2, CV_8U, cv::Scalar(255));
  for (int y = 0; y < map.height(); ++y) {
    std::uint8_t* row = mask.ptr<std::uint8_t>(map.height() - y);
    for (int x = 0; x < map.width(); ++x) row[x + 1] = map.blocked(x, y) ? 255 : 0;
  }
  return mask;
}

}  // namespace

Result<std::shared_ptr<const MapWorld>> MapWorld::create(OccupancyMap map, double outline_tolerance) {
  auto world = std::shared_ptr<MapWorld>(new MapWorld());
  const cv::Mat mask = blocked_mask(map);
  // A mask pixel (column u, row v) -> the world centre of its map cell.
  auto world_of = [&](cv::Point p) { return map.centre_of(p.x - 1, map.height() - p.y); };

  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE);
  const double half = 0.5 * map.resolution();
  for (const auto& contour : contours) {
    std::vector<cv::Point> outline;
    cv::approxPolyDP(contour, outline, outline_tolerance, true);
    if (outline.size() < 3) {
      // A speck of one or two cells: its cells' squares, so the laser sees it.
      for (const cv::Point& p : contour) {
        const Vec2 c = world_of(p);
        const Vec2 q[4] = {{c.x - half, c.y - half}, {c.x + half, c.y - half}, {c.x + half, c.y + half}, {c.x - half, c.y + half}};
        for (int k = 0; k < 4; ++k) world->walls_.push_back({q[k], q[(k + 1) % 4]});
      }
      continue;
    }
    for (std::size_t i = 0; i < outline.size(); ++i)
      world->walls_.push_back({world_of(outline[i]), world_of(outline[(i + 1) % outline.size()])});
  }
  world->grid_ = SegmentGrid(world->walls_, kWallCell);

  // Clearance: Euclidean distance transform of the free cells.
  cv::Mat free_mask;
  cv::bitwise_not(mask, free_mask);
  cv::Mat dist;
  cv::distanceTransform(free_mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  world->clearance_.resize(static_cast<std::size_t>(map.width()) * static_cast<std::size_t>(map.height()));
  for (int y = 0; y < map.height(); ++y) {
    const float* row = dist.ptr<float>(map.height() - y);
    for (int x = 0; x < map.width(); ++x)
      world->clearance_[static_cast<std::size_t>(y) * static_cast<std::size_t>(map.width()) + static_cast<std::size_t>(x)] =
          static_cast<float>(row[x + 1] * map.resolution());
  }
  world->map_ = std::move(map);
  return std::shared_ptr<const MapWorld>(std::move(world));
}

Result<std::shared_ptr<const MapWorld>> MapWorld::load(const std::string& yaml_path) {
  auto map = OccupancyMap::load(yaml_path);
  if (!map.ok()) return map.status();
  return create(std::move(map).value());
}

double MapWorld::clearance_at(int x, int y) const {
  if (!map_.inside(x, y)) return 0.0;
  return clearance_[static_cast<std::size_t>(y) * static_cast<std::size_t>(map_.width()) + static_cast<std::size_t>(x)];
}

double MapWorld::clearance(Vec2 p) const {
  const CellIndex c = map_.cell_of(p);
  return clearance_at(c.x, c.y);
}

}  // namespace agv::maps
