#include "maps/occupancy_map.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "config/yaml_section.hpp"
#include "files/small_file.hpp"

namespace agv::maps {
namespace {

constexpr std::uintmax_t kMaxYamlBytes = 64 * 1024;

struct MapYaml {
  std::string image;
  double resolution = 0.0;
  Vec2 origin;
  bool negate = false;
  double occupied_thresh = 0.65, free_thresh = 0.25;
  std::string mode = "trinary";
};

[[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& what) {
  const int line = at.Mark().line >= 0 ? at.Mark().line + 1 : 0;
  throw config::ConfigError(std::to_string(line) + ": key '" + key + "': " + what);
}

double number(const YAML::Node& n, const std::string& key) {
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) fail(n, key, "expected a finite number");
  return v;
}

const YAML::Node& required(const YAML::Node& root, const YAML::Node& n, const char* key) {
  if (!n) fail(root, key, "missing (map_server needs image, resolution, origin, negate, occupied_thresh, free_thresh)");
  return n;
}

// The keys map_server reads; all but `mode` are required there too.
MapYaml parse_map_yaml(const std::string& text) {
  const YAML::Node root = YAML::Load(text);
  if (!root.IsMap()) throw config::ConfigError("1: a map file is a mapping (image, resolution, origin, ...)");
  if (auto p = config::key_problem(root, {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"}))
    fail(p->at, p->key, p->what);
  MapYaml m;
  const YAML::Node image = root["image"], res = root["resolution"], origin = root["origin"], negate = root["negate"],
                   occ = root["occupied_thresh"], fre = root["free_thresh"], mode = root["mode"];
  required(root, image, "image");
  if (!image.IsScalar() || image.Scalar().empty()) fail(image, "image", "expected a file name");
  m.image = image.Scalar();
  m.resolution = number(required(root, res, "resolution"), "resolution");
  if (!(m.resolution > 0.0 && m.resolution <= 10.0)) fail(res, "resolution", "must lie in (0, 10] metres per cell");
  required(root, origin, "origin");
  if (!origin.IsSequence() || origin.size() != 3) fail(origin, "origin", "expected [x, y, yaw]");
  m.origin = {number(origin[0], "origin[0]"), number(origin[1], "origin[1]")};
  if (std::abs(m.origin.x) > 1e6 || std::abs(m.origin.y) > 1e6) fail(origin, "origin", "lies beyond 1e6 m");
  // Nav2's costmaps ignore a rotated origin too; refusing it beats driving on a turned map.
  if (number(origin[2], "origin[2]") != 0.0) fail(origin[2], "origin[2]", "a rotated map (yaw != 0) is not supported");
  const std::string neg = required(root, negate, "negate").IsScalar() ? negate.Scalar() : "";
  if (neg == "0" || neg == "false") m.negate = false;
  else if (neg == "1" || neg == "true") m.negate = true;
  else fail(negate, "negate", "expected 0 or 1");
  m.occupied_thresh = number(required(root, occ, "occupied_thresh"), "occupied_thresh");
  m.free_thresh = number(required(root, fre, "free_thresh"), "free_thresh");
  if (!(m.free_thresh >= 0.0 && m.free_thresh < m.occupied_thresh && m.occupied_thresh <= 1.0))
    fail(fre, "free_thresh", "need 0 <= free_thresh < occupied_thresh <= 1 (here " + config::plain(m.free_thresh) + " and " +
                                 config::plain(m.occupied_thresh) + ")");
  if (mode) {
    m.mode = mode.IsScalar() ? mode.Scalar() : "";
    if (m.mode != "trinary" && m.mode != "scale" && m.mode != "raw") fail(mode, "mode", "expected trinary | scale | raw");
  }
  return m;
}

Cell classify(double p, const MapYaml& m) {
  if (p > m.occupied_thresh) return Cell::occupied;
  if (p < m.free_thresh) return Cell::free;
  return Cell::unknown;
}

// One pixel as map_server reads it: mean of the colour channels, alpha apart.
Cell read_pixel(const cv::Mat& img, int row, int col, const MapYaml& m) {
  const int channels = img.channels();
  const std::uint8_t* px = img.ptr<std::uint8_t>(row) + static_cast<std::ptrdiff_t>(col) * channels;
  const int colours = channels == 4 || channels == 2 ? channels - 1 : channels;
  double sum = 0.0;
  for (int c = 0; c < colours; ++c) sum += px[c];
  const double shade = sum / colours;
  if (m.mode == "raw") return shade > 100.0 ? Cell::unknown : classify(shade / 100.0, m);
  if (m.mode == "scale" && colours < channels && px[channels - 1] < 255) return Cell::unknown;
  const double p = m.negate ? shade / 255.0 : (255.0 - shade) / 255.0;
  return classify(p, m);
}

// Width x height from a PNG or PNM header, before anything is decoded: a
// small file may declare a huge image, and decoding would allocate it all.
// Other formats: none (OpenCV's own pixel limit applies). A PNG without its
// IHDR chunk: -1 x -1 (libpng would print its own complaint).
std::optional<std::pair<std::int64_t, std::int64_t>> declared_size(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[64] = {};
  in.read(head, sizeof head);
  const auto got = in.gcount();
  const auto byte = [&](int i) { return static_cast<std::uint8_t>(head[i]); };
  if (got >= 8 && std::memcmp(head, "\x89PNG\r\n\x1a\n", 8) == 0) {
    if (got < 24 || std::memcmp(head + 12, "IHDR", 4) != 0) return std::pair{std::int64_t{-1}, std::int64_t{-1}};
    auto be32 = [&](int i) { return (std::int64_t{byte(i)} << 24) | (byte(i + 1) << 16) | (byte(i + 2) << 8) | byte(i + 3); };
    return std::pair{be32(16), be32(20)};
  }
  if (got >= 2 && head[0] == 'P' && head[1] >= '1' && head[1] <= '6') {
    std::istringstream text(std::string(head + 2, static_cast<std::size_t>(got - 2)));
    std::vector<std::int64_t> numbers;
    std::string word;
    while (numbers.size() < 2 && text >> word) {
      if (word[0] == '#') {  // a comment runs to the end of its line
        std::getline(text, word);
        continue;
      }
      char* end = nullptr;
      const long long v = std::strtoll(word.c_str(), &end, 10);
      if (*end != '\0' || v < 0) return std::nullopt;
      numbers.push_back(v);
    }
    if (numbers.size() == 2) return std::pair{numbers[0], numbers[1]};
  }
  return std::nullopt;
}

}  // namespace

Result<OccupancyMap> OccupancyMap::create(int width, int height, double resolution, Vec2 origin, std::vector<Cell> cells) {
  if (width < 1 || height < 1 || static_cast<std::int64_t>(width) * height > kMaxMapCells)
    return Status{StatusCode::out_of_range, "a map needs 1 to " + std::to_string(kMaxMapCells) + " cells (got " +
                                                std::to_string(width) + " x " + std::to_string(height) + ")"};
  if (cells.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    return Status{StatusCode::invalid_argument, "a " + std::to_string(width) + " x " + std::to_string(height) + " map needs " +
                                                    std::to_string(width * height) + " cells, got " + std::to_string(cells.size())};
  if (!(resolution > 0.0) || !std::isfinite(origin.x) || !std::isfinite(origin.y))
    return Status{StatusCode::invalid_argument, "a map needs a positive resolution and a finite origin"};
  OccupancyMap map;
  map.width_ = width, map.height_ = height, map.resolution_ = resolution, map.origin_ = origin;
  map.cells_ = std::move(cells);
  return map;
}

Result<OccupancyMap> OccupancyMap::load(const std::string& yaml_path) {
  auto text = files::read_small_file(yaml_path, kMaxYamlBytes);
  if (!text.ok()) return Status{text.status().code(), "map: " + text.status().message()};
  MapYaml m;
  try {
    m = parse_map_yaml(*text);
  } catch (const config::ConfigError& e) {
    return Status{StatusCode::parse_error, yaml_path + ":" + e.what()};
  } catch (const YAML::Exception& e) {
    return Status{StatusCode::parse_error, yaml_path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg};
  }
  namespace fs = std::filesystem;
  const fs::path image = fs::path(m.image).is_absolute() ? fs::path(m.image) : fs::path(yaml_path).parent_path() / m.image;
  std::error_code ec;
  if (!fs::is_regular_file(image, ec))
    return Status{StatusCode::io_error, yaml_path + ": key 'image': no image file " + image.string()};
  const auto size = declared_size(image.string());
  if (size && size->first < 0) return Status{StatusCode::parse_error, image.string() + ": not an image OpenCV can read (a PNG without its header chunk)"};
  if (size && size->first > kMaxMapCells / std::max<std::int64_t>(1, size->second))
    return Status{StatusCode::out_of_range, image.string() + ": declares " + std::to_string(size->first) + " x " + std::to_string(size->second) +
                                                " pixels, beyond the limit of " + std::to_string(kMaxMapCells) + " cells"};
  const cv::Mat img = cv::imread(image.string(), cv::IMREAD_UNCHANGED);
  if (img.empty()) return Status{StatusCode::parse_error, image.string() + ": not an image OpenCV can read (PGM, PNG, BMP, ...)"};
  if (img.depth() != CV_8U)
    return Status{StatusCode::unsupported, image.string() + ": only 8-bit images are supported (map_saver writes 8-bit)"};
  const int w = img.cols, h = img.rows;
  if (static_cast<std::int64_t>(w) * h > kMaxMapCells)
    return Status{StatusCode::out_of_range, image.string() + ": " + std::to_string(w) + " x " + std::to_string(h) + " pixels exceed " +
                                                std::to_string(kMaxMapCells) + " cells"};
  std::vector<Cell> cells(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  // The image's top row is the map's highest y.
  for (int row = 0; row < h; ++row)
    for (int col = 0; col < w; ++col)
      cells[static_cast<std::size_t>(h - 1 - row) * static_cast<std::size_t>(w) + static_cast<std::size_t>(col)] = read_pixel(img, row, col, m);
  auto map = create(w, h, m.resolution, m.origin, std::move(cells));
  if (map.ok()) map.value().source_ = yaml_path;
  return map;
}

CellIndex OccupancyMap::cell_of(Vec2 p) const {
  const double fx = std::floor((p.x - origin_.x) / resolution_), fy = std::floor((p.y - origin_.y) / resolution_);
  // Clamped far outside, so that a wild point stays a valid (unknown) index.
  auto clamp = [](double v) { return static_cast<int>(std::clamp(v, -1.0, 2e9)); };
  return {clamp(fx), clamp(fy)};
}

Vec2 OccupancyMap::centre_of(int x, int y) const {
  return {origin_.x + (x + 0.5) * resolution_, origin_.y + (y + 0.5) * resolution_};
}

}  // namespace agv::maps
