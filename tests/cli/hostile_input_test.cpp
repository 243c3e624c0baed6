// Hostile and careless input, as users give it: every case runs the real
// `agv` and asserts the exit code (2 for bad input, 1 for a check that ran
// and failed) and the one line that says why; where work is at stake, that
// nothing was lost or overwritten. No case may crash (exit -1) or hang.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "run_agv.hpp"

namespace {

namespace fs = std::filesystem;
using agv::test::agv_exec;
using agv::test::CommandResult;

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(AGV_TEST_TMP) / ("hostile_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// "s3.yaml" from ("s", 3, ".yaml"), appended piece by piece (GCC 12 warns,
// wrongly, of overlapping copies for "literal" + std::string temporaries).
std::string numbered(const char* prefix, std::size_t i, const char* suffix) {
  std::string name(prefix);
  name += std::to_string(i);
  name += suffix;
  return name;
}

std::string write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

const std::string kTiny = std::string(AGV_TEST_SRC) + "/learn/tiny.yaml";

void expect_refused(const CommandResult& r, int code, const std::string& fragment, const std::string& what) {
  EXPECT_EQ(r.exit_code, code) << what << "\n" << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << what << ": stderr was: " << r.err;
  // One line, and no raw control characters reach the terminal.
  EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": " << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << what;
}

struct Case {
  const char* name;
  const char* text;
  const char* fragment;
};

TEST(HostileConfig, EveryBadConfigIsOneClearLineAndExitTwo) {
  const fs::path d = fresh("config");
  const Case cases[] = {
      {"typo", "learner:\n  gama: 0.9\n", "key 'learner.gama': unknown key"},
      {"duplicate", "seed: 1\nseed: 2\n", "key 'seed': given twice"},
      {"gamma", "learner:\n  gamma: 1.5\n", "key 'learner.gamma': 1.5 is outside [0, 0.9999]"},
      {"zero_hidden", "learner:\n  actor_hidden: [0, 128]\n", "key 'learner.actor_hidden': 0 is outside [1, 4096]"},
      {"probability", "env:\n  curve_probability: 7\n", "key 'env.curve_probability': 7 is outside [0, 1]"},
      {"sigma", "noise:\n  sigma_start: -0.4\n", "key 'noise.sigma_start': -0.4 is outside [0, 10]"},
      {"seed_negative", "seed: -1\n", "key 'seed': '-1' is not a whole number"},
      {"seed_huge", "seed: 18446744073709551616\n", "key 'seed': '18446744073709551616' is not a whole number"},
      {"seed_float", "seed: 1e23\n", "key 'seed': '1e23' is not a whole number"},
      {"warmup", "learner:\n  warmup_steps: 1e12\n", "key 'learner.warmup_steps'"},
      {"agvs", "env:\n  other_agvs: 1000000\n", "key 'env.other_agvs': 1000000 is outside [0, 8]"},
      {"buffer", "learner:\n  buffer_size: 1e11\n", "key 'learner.buffer_size': 100000000000 is outside [1, 100000000]"},
      {"buffer_memory", "learner:\n  buffer_size: 100000000\n", "needs 44.0 GB of replay memory"},
      {"hidden_huge", "learner:\n  critic_hidden: [100000]\n", "100000 is outside [1, 4096]"},
      {"not_a_map", "- 1\n- 2\n", "expected a mapping"},
      {"syntax", "learner: [\n", ""},  // yaml-cpp's own words: checked for file:line below
      {"algo", "algo: ppo\n", "key 'algo': expected one of ddpg | td3"},
      {"stop_cost", "reward:\n  stop_cost: -1\n", "key 'reward.stop_cost': -1 is outside [0, 100]"},
      {"reward_typo", "reward:\n  colision: -100\n", "key 'reward.colision': unknown key"},
      {"planner", "env:\n  other_agv_planners: [self, drl]\n", "key 'env.other_agv_planners': expected one of blind | tentacle-rule | self"},
      {"planners_empty", "env:\n  other_agv_planners: []\n", "key 'env.other_agv_planners': expected a list of 1 to 8 names"},
      {"order", "env:\n  obstacles_min: 3\n  obstacles_max: 1\n", "env.obstacles_max' : is below"},
  };
  for (const Case& c : cases) {
    const std::string file = write(d / (std::string(c.name) + ".yaml"), c.text);
    const CommandResult r = agv_exec({"train", "--config", file, "--out", (d / "run").string(), "--steps", "1"});
    if (std::string(c.name) == "syntax") {  // yaml-cpp's own words; the file and line must be there
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_NE(r.err.find(file + ":"), std::string::npos) << r.err;
      continue;
    }
    if (std::string(c.name) == "order") {
      expect_refused(r, 2, "key 'env.obstacles_max': is below env.obstacles_min", c.name);
      continue;
    }
    expect_refused(r, 2, c.fragment, c.name);
    EXPECT_FALSE(fs::exists(d / "run" / "checkpoint.bin")) << c.name << ": a refused config must not start a run";
  }
  expect_refused(agv_exec({"train", "--config", "/dev/zero", "--out", (d / "run").string()}), 2, "is not a regular file", "/dev/zero");
  expect_refused(agv_exec({"train", "--out", (d / "run").string(), "--validation-suites", "random-statc"}), 2, "random-statc not in",
                 "a misspelt validation suite");
  expect_refused(agv_exec({"train", "--out", (d / "run").string(), "--until-success", "1.5"}), 2, "--until-success", "a target above 1");
  EXPECT_FALSE(fs::exists(d / "run" / "checkpoint.bin")) << "a refused command line must not start a run";
}

TEST(HostileScenario, EveryBadScenarioIsOneClearLineAndExitTwo) {
  const fs::path d = fresh("scenario");
  const std::string ok = "aisle_width: 2.0\npath: [[0, 0], [10, 0]]\n";
  std::string many = ok + "start: {x: 0.5, y: 0}\nobstacles:\n";
  for (int i = 0; i < 2000; ++i) many += "  - {x: 5, y: 50, r: 0.1}\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {ok + "start: {x: 0.5, y: 0}\nstart: {x: 1, y: 0}\n", "key 'start': given twice"},
      {ok + "start: {x: 0.5, y: 0, z: 1}\n", "key 'start.z': unknown key"},
      {"aisle_width: 2.0\npath: [[0, 0], [10000000, 0]]\nstart: {x: 0.5, y: 0}\n", "key 'path[1][0]': 10000000 is outside [-10000, 10000]"},
      {"aisle_width: 2.0\npath: [[0, 0], [1000, 0], {arc: {radius: 9000, angle_deg: 350}}]\nstart: {x: 0.5, y: 0}\n",
       "key 'path': longer than the limit of 5000 m"},
      {ok + "start: {x: 0.5, y: 50}\n", "the start lies 50 m from the path, outside the aisle"},
      {ok + "start: {x: 1e300, y: 0}\n", "key 'start.x': 1e+300 is outside"},
      {"aisle_width: 2.0\npath: [[0, 0], [10, 0], [10, 5], [5, 5], [5, -5], [20, -5]]\nstart: {x: 0.5, y: 0}\ngoal_distance: 30\n",
       "key 'path': crosses itself"},
      {many, "key 'obstacles': 2000 exceed the limit of 1000"},
      {ok + "start: {x: 0.5, y: 0}\nseed: -1\n", "key 'seed': '-1' is not a whole number"},
      {ok + "start: {x: 0.5, y: 0}\nobstacles:\n  - {x: 5, y: 0, r: 0.3, colour: red}\n", "key 'obstacles[0].colour': unknown key"},
      {ok + "start: {x: 0.5, y: 0}\npath: [[0, 0], [5, 0]]\n", "key 'path': given twice"},
      {"\x01\x02\x03 not yaml: [", "scenario"},
      {ok + "start: {x: 0.5, y: 0}\nobstacles:\n  - {x: 5, y: 0.5, r: 0.3}\nagvs:\n  - {start: {x: 5.2, y: 0.3, theta: 3.14159265}, path: [[5.2, 0.3], [0, 0.3]]}\n",
       "agvs[0] starts overlapping obstacle 0"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string file = write(d / numbered("s", i, ".yaml"), cases[i].first);
    expect_refused(agv_exec({"sim", "--scenario", file, "--policy", "straight"}), 2, cases[i].second, "scenario " + std::to_string(i));
  }
  expect_refused(agv_exec({"sim", "--scenario", "/dev/zero"}), 2, "is not a regular file", "/dev/zero");
  // The message names what was asked, not a build machine's path.
  const CommandResult missing = agv_exec({"sim", "--scenario", "no-such-scenario"});
  expect_refused(missing, 2, "no scenario file 'no-such-scenario'", "missing");
  EXPECT_EQ(missing.err.find(AGV_TEST_SRC), std::string::npos) << missing.err;
}

TEST(HostileMap, EveryBadMapIsOneClearLineAndExitTwo) {
  const fs::path d = fresh("map");
  // A 4 x 4 m room at 0.1 m per pixel, written as a PGM by hand.
  std::string pgm = "P5\n40 40\n255\n";
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) pgm += static_cast<char>(x == 0 || y == 0 || x == 39 || y == 39 ? 0 : 254);
  write(d / "room.pgm", pgm);
  write(d / "huge.pgm", "P5\n# a small file declaring a huge image\n200000 200000\n255\n" + std::string(64, '\0'));
  write(d / "junk.png", "\x89PNG\r\n\x1a\n not really");
  const std::string keys = "resolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"image: huge.pgm\n" + keys, "declares 200000 x 200000 pixels, beyond the limit"},
      {"image: junk.png\n" + keys, "not an image OpenCV can read"},
      {"image: .\n" + keys, "no image file"},
      {"image: room.pgm\n" + keys + "free_tresh: 0.1\n", "key 'free_tresh': unknown key"},
      {"image: room.pgm\nresolution: nan\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "key 'resolution'"},
      {"\x01\x02 not yaml: [", "map"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string file = write(d / numbered("m", i, ".yaml"), cases[i].first);
    expect_refused(agv_exec({"eval", "--map", file, "--planner", "tentacle-rule", "--episodes", "2"}), 2, cases[i].second,
                   "map " + std::to_string(i));
  }
  expect_refused(agv_exec({"eval", "--map", "/dev/zero"}), 2, "is not a regular file", "/dev/zero");
  const std::string room = write(d / "room.yaml", "image: room.pgm\n" + keys);
  expect_refused(agv_exec({"sim", "--map", room, "--from", "0.05,2", "--to", "3,2"}), 2, "the start (0.05, 2) is", "start in a wall");
  expect_refused(agv_exec({"sim", "--map", room, "--from", "1,2", "--to", "nan,2"}), 2, "the goal (nan, 2) lies outside the map", "NaN goal");
  expect_refused(agv_exec({"sim", "--map", room, "--from", "1,2"}), 2, "--map needs --from X,Y and --to X,Y", "no goal");
  expect_refused(agv_exec({"eval", "--map", room, "--planner", "tentacle-rule"}), 2, "found no start and goal", "a room too small for routes");
}

TEST(HostileTrain, NothingIsLostAndNothingHangs) {
  const fs::path d = fresh("train");
  const std::string out = (d / "run").string();
  ASSERT_EQ(agv_exec({"train", "--config", kTiny, "--out", out, "--steps", "30", "--threads", "1"}).exit_code, 0);
  const std::string checkpoint = slurp(d / "run" / "checkpoint.bin"), best = slurp(d / "run" / "best.onnx");
  // A folder holding a run is neither overwritten nor resumed by accident.
  expect_refused(agv_exec({"train", "--config", kTiny, "--out", out, "--steps", "5"}), 2, "holds a training run", "existing run");
  EXPECT_EQ(slurp(d / "run" / "checkpoint.bin"), checkpoint);
  EXPECT_EQ(slurp(d / "run" / "best.onnx"), best);
  expect_refused(agv_exec({"train", "--config", kTiny, "--out", (d / "empty").string(), "--resume", "--steps", "5"}), 2,
                 "--resume: no checkpoint.bin", "resume without checkpoint");
  EXPECT_FALSE(fs::exists(d / "empty" / "models"));
  // --force keeps the old run aside, whole.
  ASSERT_EQ(agv_exec({"train", "--config", kTiny, "--out", out, "--steps", "5", "--threads", "1", "--force"}).exit_code, 0);
  EXPECT_EQ(slurp(d / "run.old-1" / "checkpoint.bin"), checkpoint);
  // Durations that would never end, or end at once.
  expect_refused(agv_exec({"train", "--config", kTiny, "--out", (d / "nan").string(), "--minutes", "nan"}), 2, "--minutes",
                 "--minutes nan");
  expect_refused(agv_exec({"train", "--config", kTiny, "--out", (d / "inf").string(), "--minutes", "inf"}), 2, "--minutes",
                 "--minutes inf");
  expect_refused(agv_exec({"vehicle", "--seconds", "nan"}), 2, "--seconds", "vehicle --seconds nan");
  expect_refused(agv_exec({"eval", "--seed", "-1"}), 2, "--seed", "eval --seed -1");
  expect_refused(agv_exec({"sim", "--seed", "18446744073709551616"}), 2, "--seed", "sim --seed 2^64");
}

TEST(HostileCheckpoint, CorruptCheckpointsAreRefusedAndKept) {
  const fs::path d = fresh("checkpoint");
  const fs::path run = d / "run";
  ASSERT_EQ(agv_exec({"train", "--config", kTiny, "--out", run.string(), "--steps", "30", "--threads", "1"}).exit_code, 0);
  const std::string good = slurp(run / "checkpoint.bin");
  ASSERT_GT(good.size(), 1000u);
  auto resume = [&] { return agv_exec({"train", "--config", kTiny, "--out", run.string(), "--resume", "--steps", "60", "--threads", "1"}); };
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;  // one bit in a weight
  std::string header_size = good;
  header_size[24] ^= 0x01;           // the announced payload size
  const std::vector<std::pair<std::string, std::string>> cases = {
      {flipped, "checksum mismatch"},
      {good.substr(0, good.size() / 2), "truncated, or bytes appended"},
      {good + std::string(4096, 'x'), "truncated, or bytes appended"},
      {header_size, "truncated, or bytes appended"},
      {std::string(64, '\0'), "not an agv checkpoint"},
      {"", "too short"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    write(run / "checkpoint.bin", cases[i].first);
    const std::string models_before = slurp(run / "actor.onnx");
    expect_refused(resume(), 2, cases[i].second, "checkpoint case " + std::to_string(i));
    EXPECT_EQ(slurp(run / "actor.onnx"), models_before) << "a refused resume must not write models";
  }
  fs::remove(run / "checkpoint.bin");
  fs::create_symlink("/dev/zero", run / "checkpoint.bin");
  expect_refused(resume(), 2, "not a regular file", "/dev/zero checkpoint");
  fs::remove(run / "checkpoint.bin");
  write(run / "checkpoint.bin", good);
  EXPECT_EQ(resume().exit_code, 0) << "the good checkpoint still resumes";
}

TEST(HostileKeys, AKeyIsNeverOverwritten) {
  const fs::path d = fresh("keys");
  ASSERT_EQ(agv_exec({"keygen", "--out", (d / "k").string()}).exit_code, 0);
  const std::string key = slurp(d / "k.key");
  expect_refused(agv_exec({"keygen", "--out", (d / "k").string()}), 2, "is never overwritten", "keygen over a key");
  EXPECT_EQ(slurp(d / "k.key"), key);
  expect_refused(agv_exec({"keygen", "--out", d.string() + "/"}), 2, "is a folder", "keygen into a folder");
  EXPECT_FALSE(fs::exists(d / ".key"));
  EXPECT_EQ(fs::status(d / "k.key").permissions() & fs::perms::others_read, fs::perms::none) << "a private key is the owner's only";
}

TEST(HostilePush, VersionsAreBoundedAndNothingDeliveredIsNotSuccess) {
  setenv("CYCLONEDDS_URI", "file://" AGV_TEST_SRC "/../proto/cyclonedds-loopback.xml", 1);
  const fs::path d = fresh("push");
  ASSERT_EQ(agv_exec({"keygen", "--out", (d / "k").string()}).exit_code, 0);
  const std::string model = std::string(AGV_TEST_SRC) + "/../models/agv_actor.onnx", key = (d / "k.key").string();
  const std::string domain = std::to_string(171 + getpid() % 29);  // its own range (tests/CMakeLists.txt): no vehicle listens there
  for (const char* bad : {"9223372036854775808", "-1", "0", "1e9"})
    expect_refused(agv_exec({"push", model, "--key", key, "--domain", domain, "--version", bad, "--wait", "0"}), 2,
                   "--version: model version", std::string("--version ") + bad);
  // The version pushed is the model's own, from its metadata.
  const std::string check = agv_exec({"onnx", "check", model}).out, field = "agv.model_version = ";
  const std::size_t at = check.find(field);
  ASSERT_NE(at, std::string::npos) << check;
  const std::string version = check.substr(at + field.size(), check.find('\n', at) - at - field.size());
  ASSERT_FALSE(version.empty());
  expect_refused(agv_exec({"push", model, "--key", key, "--domain", domain, "--wait", "0.5"}), 1,
                 "0 of at least 1 vehicle(s) took agv_actor version " + version + " ", "push to nobody");
  EXPECT_EQ(agv_exec({"push", model, "--key", key, "--domain", domain, "--wait", "0", "--min-vehicles", "0"}).exit_code, 0)
      << "with --min-vehicles 0 a publish alone is enough";
}

TEST(HostileCli, NamesAreEscapedAndCutAndSubcommandsListed) {
  const CommandResult unknown = agv_exec({"frobnicate"});
  expect_refused(unknown, 2, "unknown subcommand 'frobnicate' (known: sim, bench, onnx, train, eval, keygen, push, vehicle, fleet, worker, figures, curves, replay, drive)", "unknown subcommand");
  const CommandResult esc = agv_exec({"sim", "--scenario", "evil\x1b[2Jname"});
  expect_refused(esc, 2, "evil\\x1b[2Jname", "escape characters");
  const CommandResult longname = agv_exec({"sim", "--scenario", std::string(100000, 'a')});
  EXPECT_EQ(longname.exit_code, 2);
  EXPECT_LT(longname.err.size(), 600u) << "a 100 kB name must be cut";
  expect_refused(agv_exec({"onnx", "check", "/dev/zero"}), 2, "empty input", "model from /dev/zero");
  expect_refused(agv_exec({"eval", "--model", write(fresh("model") / "junk.onnx", "not a model at all")}), 2, "not an ONNX model",
                 "junk model");
}

}  // namespace
