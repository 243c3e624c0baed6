// Maps of workshops: the Nav2 map_server format as map_server reads it, walls
// and clearance, A* routes, map scenarios and episodes on maps drawn here
// (OpenCV images written to a temporary folder), and the two public warehouse
// maps where they are present.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eval/episode.hpp"
#include "eval/evaluation.hpp"
#include "eval/suites.hpp"
#include "learn/train_config.hpp"
#include "maps/grid_planner.hpp"
#include "policies/scripted_policies.hpp"
#include "sim/environment.hpp"
#include "sim/laser_scanner.hpp"
#include "sim/map_route.hpp"

namespace agv {
namespace {

namespace fs = std::filesystem;

// A temporary folder per test, removed after it.
struct TempDir {
  fs::path path;
  TempDir() : path(fs::temp_directory_path() / ("agv-map-" + std::to_string(::getpid()) + "-" +
                                                 ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string map_yaml(const std::string& image, const std::string& extra = "") {
  return "image: " + image + "\nresolution: 0.05\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra;
}

// A room of `w` x `h` m at 0.05 m per pixel: a wall of 0.1 m all round
// (map_saver colours: 254 free, 0 occupied, 205 unknown).
cv::Mat room(double w, double h) {
  cv::Mat img(static_cast<int>(h / 0.05), static_cast<int>(w / 0.05), CV_8U, cv::Scalar(254));
  cv::rectangle(img, {0, 0}, {img.cols - 1, img.rows - 1}, cv::Scalar(0), 2);
  return img;
}

// Writes `img` and its YAML; returns the YAML's path.
std::string save_map(const TempDir& dir, const cv::Mat& img, const std::string& name = "room", const std::string& ext = ".pgm") {
  cv::imwrite(dir.file(name + ext), img);
  write_text(dir.file(name + ".yaml"), map_yaml(name + ext));
  return dir.file(name + ".yaml");
}

TEST(OccupancyMap, ReadsPixelsAsMapServerDoesWithTheImageTopAtTheHighestY) {
  TempDir dir;
  cv::Mat img(40, 60, CV_8U, cv::Scalar(254));
  img.at<std::uint8_t>(0, 0) = 0;     // top-left: occupied, at the map's highest row
  img.at<std::uint8_t>(39, 59) = 205; // bottom-right: unknown
  img.at<std::uint8_t>(39, 0) = 100;  // p = 0.61: between the thresholds, unknown
  img.at<std::uint8_t>(20, 30) = 60;  // p = 0.76: occupied
  auto map = maps::OccupancyMap::load(save_map(dir, img));
  ASSERT_TRUE(map.ok()) << map.status().to_string();
  EXPECT_EQ(map->width(), 60);
  EXPECT_EQ(map->height(), 40);
  EXPECT_EQ(map->at(0, 39), maps::Cell::occupied);
  EXPECT_EQ(map->at(59, 0), maps::Cell::unknown);
  EXPECT_EQ(map->at(0, 0), maps::Cell::unknown);
  EXPECT_EQ(map->at(30, 19), maps::Cell::occupied);
  EXPECT_EQ(map->at(1, 1), maps::Cell::free);
  EXPECT_EQ(map->at(-1, 5), maps::Cell::unknown);  // outside
  // Cell (0, 0)'s lower-left corner is the origin.
  const maps::CellIndex c = map->cell_of({-1.0 + 0.025, -2.0 + 0.075});
  EXPECT_EQ(c.x, 0);
  EXPECT_EQ(c.y, 1);
  EXPECT_NEAR(map->centre_of(0, 0).x, -0.975, 1e-12);
}

TEST(OccupancyMap, NegateRgbAndRawModesReadAsMapServerDoes) {
  TempDir dir;
  cv::Mat grey(10, 10, CV_8U, cv::Scalar(254));
  grey.at<std::uint8_t>(5, 5) = 0;
  // negate: 1 turns white into occupied and black into free.
  cv::imwrite(dir.file("n.pgm"), grey);
  write_text(dir.file("n.yaml"), "image: n.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.2\n");
  auto neg = maps::OccupancyMap::load(dir.file("n.yaml"));
  ASSERT_TRUE(neg.ok()) << neg.status().to_string();
  EXPECT_EQ(neg->at(0, 0), maps::Cell::occupied);
  EXPECT_EQ(neg->at(5, 4), maps::Cell::free);
  // An RGB PNG: the mean of the channels.
  cv::Mat rgb(10, 10, CV_8UC3, cv::Scalar(254, 254, 254));
  rgb.at<cv::Vec3b>(5, 5) = {0, 0, 60};  // mean 20: occupied
  rgb.at<cv::Vec3b>(2, 2) = {254, 254, 0};  // mean 169: p 0.34, unknown
  cv::imwrite(dir.file("c.png"), rgb);
  write_text(dir.file("c.yaml"), map_yaml("c.png"));
  auto colour = maps::OccupancyMap::load(dir.file("c.yaml"));
  ASSERT_TRUE(colour.ok()) << colour.status().to_string();
  EXPECT_EQ(colour->at(5, 4), maps::Cell::occupied);
  EXPECT_EQ(colour->at(2, 7), maps::Cell::unknown);
  EXPECT_EQ(colour->at(0, 0), maps::Cell::free);
  // raw: pixel values are percentages.
  cv::Mat raw(10, 10, CV_8U, cv::Scalar(0));
  raw.at<std::uint8_t>(0, 0) = 100;
  raw.at<std::uint8_t>(0, 1) = 255;
  cv::imwrite(dir.file("r.pgm"), raw);
  write_text(dir.file("r.yaml"), map_yaml("r.pgm", "mode: raw\n"));
  auto r = maps::OccupancyMap::load(dir.file("r.yaml"));
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->at(0, 9), maps::Cell::occupied);
  EXPECT_EQ(r->at(1, 9), maps::Cell::unknown);
  EXPECT_EQ(r->at(5, 5), maps::Cell::free);
}

TEST(OccupancyMap, BadFilesAreRefusedNamingTheKeyOrFile) {
  TempDir dir;
  cv::imwrite(dir.file("m.pgm"), room(2, 2));
  const struct {
    std::string yaml, expect;
  } cases[] = {
      {"resolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "'image'"},
      {map_yaml("m.pgm", "ocupied_thresh: 0.6\n"), "ocupied_thresh"},
      {"image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0.5]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "rotated"},
      {"image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "'resolution'"},
      {"image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.1\nfree_thresh: 0.2\n", "free_thresh"},
      {"image: m.pgm\nresolution: 0.05\norigin: [0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "'origin'"},
      {"image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 2\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "'negate'"},
      {map_yaml("m.pgm", "mode: fancy\n"), "'mode'"},
      {map_yaml("missing.pgm"), "missing.pgm"},
      {map_yaml("bad.yaml"), "not an image"},
      {"image: [m.pgm\n", "bad.yaml:"},
  };
  for (const auto& c : cases) {
    write_text(dir.file("bad.yaml"), c.yaml);
    auto map = maps::OccupancyMap::load(dir.file("bad.yaml"));
    ASSERT_FALSE(map.ok()) << c.yaml;
    EXPECT_NE(map.status().message().find(c.expect), std::string::npos) << c.yaml << " -> " << map.status().message();
  }
  EXPECT_FALSE(maps::OccupancyMap::load(dir.file("none.yaml")).ok());
}

TEST(MapWorld, TheLaserSeesTheWallsAndTheClearanceIsTheDistanceToThem) {
  TempDir dir;
  cv::Mat img = room(6, 4);
  // A box 1 m wide, its left face at x = 3.0 in the world (origin x = -1).
  cv::rectangle(img, {80, 30}, {99, 49}, cv::Scalar(0), cv::FILLED);
  auto world = maps::MapWorld::load(save_map(dir, img));
  ASSERT_TRUE(world.ok()) << world.status().to_string();
  ASSERT_FALSE((*world)->walls().empty());
  // The box covers x 3.0 .. 4.0, y -0.5 .. 0.5. From (1.0, 0.0), looking
  // along +x: its face, where the outline runs through the centres of its
  // outer cells (x = 3.025).
  LaserConfig laser;
  laser.angle_min = -0.01, laser.angle_max = 0.01, laser.beams = 3, laser.mount = {0.0, 0.0};
  sim::LaserScanner scanner(laser, 0.0);
  std::vector<float> ranges(3);
  const Pose2 pose{1.0, 0.0, 0.0};
  std::vector<std::uint32_t> ids;
  (*world)->walls_near(pose.position(), 9.0, ids);
  std::vector<Segment> walls;
  for (auto i : ids) walls.push_back((*world)->walls()[i]);
  scanner.scan(pose, {}, walls, nullptr, ranges);
  EXPECT_NEAR(ranges[1], 2.025, 0.05);
  // Down to the room's bottom wall (cells at y -2.0 .. -1.9, centres -1.975, -1.925).
  EXPECT_NEAR((*world)->clearance({1.0, -1.0}), 0.95, 0.06);
  EXPECT_EQ((*world)->clearance({3.5, 0.0}), 0.0);  // inside the box
  EXPECT_EQ((*world)->clearance({50.0, 0.5}), 0.0);  // off the map
}

TEST(GridPlanner, RoutesAroundWallsKeepingClearanceOrSaysWhyNot) {
  TempDir dir;
  cv::Mat img = room(10, 6);
  // A wall across the room from the bottom up to 1.5 m below the top: the
  // route from the left half to the right half must go over it.
  cv::rectangle(img, {98, 30}, {101, 119}, cv::Scalar(0), cv::FILLED);
  auto world = maps::MapWorld::load(save_map(dir, img));
  ASSERT_TRUE(world.ok()) << world.status().to_string();
  const Vec2 from{0.5, -0.5}, to{7.5, -0.5};
  auto route = maps::plan_grid_path(**world, from, to);
  ASSERT_TRUE(route.ok()) << route.status().to_string();
  EXPECT_EQ(route->front().x, from.x);
  EXPECT_EQ(route->back().y, to.y);
  double top = -1e9, length = 0.0;
  for (std::size_t i = 0; i < route->size(); ++i) {
    top = std::max(top, (*route)[i].y);
    if (i > 0) length += norm((*route)[i] - (*route)[i - 1]);
    if (i > 0 && i + 1 < route->size()) {
      EXPECT_GE((*world)->clearance((*route)[i]), 0.4 - 0.08) << i;
    }
  }
  EXPECT_GT(top, 3.0 - 2.0 - 0.5 + 1.5);  // over the wall's end at y = 2.5
  EXPECT_LT(length, 20.0);
  // Ends in a wall, and a goal nobody can reach.
  auto blocked = maps::plan_grid_path(**world, {3.95, 0.0}, to);
  ASSERT_FALSE(blocked.ok());
  EXPECT_NE(blocked.status().message().find("the start (3.95, 0)"), std::string::npos) << blocked.status().message();
  cv::rectangle(img, {140, 20}, {190, 70}, cv::Scalar(0), 3);  // a closed pen on the right
  auto penned = maps::MapWorld::load(save_map(dir, img, "pen"));
  ASSERT_TRUE(penned.ok());
  auto none = maps::plan_grid_path(**penned, from, {7.25, 1.25});
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("no route"), std::string::npos) << none.status().message();
}

TEST(MapRoute, TheTentacleRuleDrivesAPlannedRouteAndAStraightDriveHitsTheWall) {
  TempDir dir;
  cv::Mat img = room(12, 6);
  cv::rectangle(img, {118, 0}, {121, 79}, cv::Scalar(0), cv::FILLED);  // a wall from the top down to the middle
  auto world = maps::MapWorld::load(save_map(dir, img));
  ASSERT_TRUE(world.ok());
  auto sc = sim::map_route_scenario(*world, {1.0, 1.0}, {9.5, 1.0});
  ASSERT_TRUE(sc.ok()) << sc.status().to_string();
  EXPECT_GE(sc->aisle_width, 0.8);
  EXPECT_LE(sc->aisle_width, 2.0);
  EXPECT_EQ(sc->goal_distance, 0.0);
  auto env = sim::Environment::create(*sc, {});
  ASSERT_TRUE(env.ok()) << env.status().to_string();
  EXPECT_NE(env->map(), nullptr);
  const sim::Environment initial = *env;
  StateBuilder builder(sim::state_spec_for(env->config()));
  auto rule = policies::make_tentacle_rule_policy(builder.spec(), {});
  const eval::EpisodeRecord rec = eval::run_episode(*env, *rule, builder);
  EXPECT_EQ(rec.outcome, sim::Outcome::success) << (rec.contact ? rec.contact->with : "");
  EXPECT_NEAR(rec.trajectory.back().x, 9.5, 1.0);
  // Straight ahead from the start runs into the wall at x = 5: a wall contact, the ego's fault.
  sim::Environment straight = initial;
  auto ahead = policies::make_straight_policy(0.5);
  const eval::EpisodeRecord hit = eval::run_episode(straight, *ahead, builder);
  if (hit.outcome == sim::Outcome::collision) {
    ASSERT_TRUE(hit.contact);
    EXPECT_EQ(hit.contact->kind, sim::Contact::Kind::wall);
    EXPECT_TRUE(hit.contact->ego_at_fault);
    const eval::EpisodeMetrics m = eval::measure(initial, hit);
    EXPECT_TRUE(m.static_collision);
  } else {
    ADD_FAILURE() << "driving straight at the wall ended in " << sim::to_string(hit.outcome);
  }
}

TEST(MapRoute, ScenarioFilesNameAMapAndPlanFromTo) {
  TempDir dir;
  save_map(dir, room(8, 4));
  write_text(dir.file("s.yaml"), "name: across\nmap: room.yaml\nfrom: [0.5, 0.0]\nto: [5.5, 0.0]\nobstacles:\n  - {x: 3.0, y: 0.6, r: 0.3}\n");
  auto sc = sim::load_scenario(dir.file("s.yaml"));
  ASSERT_TRUE(sc.ok()) << sc.status().to_string();
  EXPECT_EQ(sc->name, "across");
  ASSERT_NE(sc->map, nullptr);
  EXPECT_EQ(sc->obstacles.size(), 1u);
  EXPECT_TRUE(sim::Environment::create(*sc, {}).ok());
  // A given path on a map keeps its aisle width.
  write_text(dir.file("p.yaml"), "map: room.yaml\naisle_width: 1.5\npath: [[0.5, 0], [5.5, 0]]\nstart: {x: 0.5, y: 0, theta: 0}\n");
  auto given = sim::load_scenario(dir.file("p.yaml"));
  ASSERT_TRUE(given.ok()) << given.status().to_string();
  EXPECT_EQ(given->aisle_width, 1.5);
  EXPECT_NE(given->map, nullptr);
  const struct {
    std::string yaml, expect;
  } bad[] = {
      {"from: [0, 0]\nto: [1, 0]\n", "'from': needs a map"},
      {"map: room.yaml\nfrom: [0.5, 0]\n", "'to'"},
      {"map: room.yaml\nfrom: [0.5, 0]\nto: [5.5, 0]\npath: [[0, 0], [1, 0]]\n", "'path'"},
      {"map: nothere.yaml\nfrom: [0.5, 0]\nto: [5.5, 0]\n", "key 'map'"},
      {"map: room.yaml\nfrom: [0.5, 0]\nto: [50, 0]\n", "the goal (50, 0) lies outside the map"},
  };
  for (const auto& c : bad) {
    write_text(dir.file("b.yaml"), c.yaml);
    auto s = sim::load_scenario(dir.file("b.yaml"));
    ASSERT_FALSE(s.ok()) << c.yaml;
    EXPECT_NE(s.status().message().find(c.expect), std::string::npos) << c.yaml << " -> " << s.status().message();
  }
}

TEST(MapRoute, RandomScenesAreSeededAndLeaveRoomBesideEveryObstacle) {
  TempDir dir;
  cv::Mat img = room(20, 12);
  cv::rectangle(img, {100, 60}, {300, 100}, cv::Scalar(0), cv::FILLED);  // a shelf block
  auto world = maps::MapWorld::load(save_map(dir, img));
  ASSERT_TRUE(world.ok());
  sim::RandomMapConfig cfg;
  cfg.obstacles_min = 1, cfg.obstacles_max = 2;
  auto a = sim::random_map_scenario(*world, cfg, 7), b = sim::random_map_scenario(*world, cfg, 7), c = sim::random_map_scenario(*world, cfg, 8);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok()) << a.status().to_string();
  ASSERT_EQ(a->path.size(), b->path.size());
  EXPECT_EQ(std::get<Vec2>(a->path.back()).x, std::get<Vec2>(b->path.back()).x);
  EXPECT_EQ(a->obstacles.size(), b->obstacles.size());
  EXPECT_NE(std::get<Vec2>(a->path.back()).x, std::get<Vec2>(c->path.back()).x);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    auto sc = sim::random_map_scenario(*world, cfg, seed);
    ASSERT_TRUE(sc.ok()) << sc.status().to_string();
    const double d = norm(std::get<Vec2>(sc->path.back()) - std::get<Vec2>(sc->path.front()));
    EXPECT_GE(d, cfg.min_distance - 1e-9);
    auto env = sim::Environment::create(*sc, {});
    ASSERT_TRUE(env.ok()) << seed << ": " << env.status().to_string();
    for (const sim::MovingCircle& o : env->obstacles())
      if (!o.motion.moves()) {
        EXPECT_GE((*world)->clearance(o.circle.center), o.circle.radius) << seed;
      }
  }
}

TEST(TrainingOnMaps, EnvMapsAreReadRelativeToTheConfigAndCheckedWhenRead) {
  TempDir dir;
  cv::Mat img = room(20, 12);
  save_map(dir, img);
  write_text(dir.file("train.yaml"), "env:\n  obstacles_max: 1\n  maps: [room.yaml]\n  mixture:\n    - {weight: 1}\n    - {weight: 2, maps: []}\n");
  auto cfg = learn::load_train_config(dir.file("train.yaml"));
  ASSERT_TRUE(cfg.ok()) << cfg.status().to_string();
  const std::vector<learn::SceneKind> kinds = cfg->scene_kinds();
  ASSERT_EQ(kinds.size(), 2u);
  ASSERT_EQ(kinds[0].maps.size(), 1u);  // inherited from env
  EXPECT_TRUE(kinds[1].maps.empty());   // turned off
  EXPECT_EQ(kinds[0].maps[0]->map().width(), 400);
  // A map that is missing, or too small for any route, fails as the config is read.
  cv::imwrite(dir.file("tiny.pgm"), room(1.0, 1.0));
  write_text(dir.file("tiny.yaml"), map_yaml("tiny.pgm"));
  for (const auto& [maps, expect] : {std::pair{"[nothere.yaml]", "env.maps[0]"}, std::pair{"[room.yaml, tiny.yaml]", "env.maps[1]"}}) {
    write_text(dir.file("bad.yaml"), std::string("env:\n  maps: ") + maps + "\n");
    auto bad = learn::load_train_config(dir.file("bad.yaml"));
    ASSERT_FALSE(bad.ok()) << maps;
    EXPECT_NE(bad.status().message().find(expect), std::string::npos) << bad.status().message();
  }
}

// The two public warehouse maps (../shared/data/real/maps), when present.
TEST(RealWarehouseMaps, LoadAndGiveRoutesThatTheShieldedPlannerDrivesWithoutStaticCollisions) {
  const std::string dir = std::string(AGV_TEST_SRC) + "/../../shared/data/real/maps/";
  if (!fs::exists(dir)) GTEST_SKIP() << "no " << dir << ": the public maps are not part of the repository";
  for (const char* name : {"nav2_warehouse.yaml", "aws_small_warehouse_005.yaml"}) {
    auto world = maps::MapWorld::load(dir + name);
    ASSERT_TRUE(world.ok()) << world.status().to_string();
    EXPECT_GT((*world)->walls().size(), 100u) << name;
    auto suite = eval::map_suite(dir + name, 10, 1);
    ASSERT_TRUE(suite.ok()) << suite.status().to_string();
    auto factory = eval::planner_factory("tentacle-rule", nullptr);
    ASSERT_TRUE(factory.ok());
    auto summary = eval::evaluate(*factory, *suite, {});
    ASSERT_TRUE(summary.ok()) << summary.status().to_string();
    EXPECT_EQ(summary->static_collision_rate, 0.0) << name;
    EXPECT_GT(summary->success_rate, 0.3) << name;
  }
}

}  // namespace
}  // namespace agv
