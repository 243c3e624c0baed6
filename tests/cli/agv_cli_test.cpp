// End-to-end tests of the `agv` command line: real binary, real files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "run_agv.hpp"

namespace {

using agv::test::agv_exec;
using agv::test::CommandResult;

// `env`: assignments for the command's environment ("NAME=value"), or "".
CommandResult agv_with_env(const std::string& env, const std::string& args) {
  // One stderr file per call: ctest runs these tests in parallel processes.
  static int calls = 0;
  const std::string err_file = std::string(AGV_TEST_TMP) + "/agv_cli_stderr_" + std::to_string(getpid()) + "_" +
                               std::to_string(++calls) + ".txt";
  const std::string cmd = (env.empty() ? "" : env + " ") + std::string(AGV_BIN) + " " + args + " 2>" + err_file;
  CommandResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err_file);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  std::remove(err_file.c_str());
  return r;
}

CommandResult agv(const std::string& args) { return agv_with_env("", args); }

TEST(AgvSim, StraightPolicyHitsTheFirstPaperObstacle) {
  const CommandResult r = agv("sim --scenario paper-straight.yaml --policy straight --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["outcome"], "collision");
  EXPECT_EQ(j["collision"]["with"], "obstacle 0");
  EXPECT_NEAR(j["collision"]["x"].get<double>(), 2.40, 1e-9);
  EXPECT_NEAR(j["collision"]["y"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(j["steps"], 48);
  EXPECT_EQ(j["trajectory"].size(), 49u);
  EXPECT_EQ(j["trajectory"][0].size(), 3u);
  EXPECT_EQ(j["reward"]["collision"], -100.0);
  for (const char* term : {"tangent", "normal", "zone", "total"}) EXPECT_TRUE(j["reward"].contains(term));
}

TEST(AgvSim, TentacleRuleSucceedsOnBothPaperScenariosAndDraws) {
  for (const char* name : {"paper-straight", "paper-turn"}) {
    const std::string png = std::string(AGV_TEST_TMP) + "/" + name + ".png";
    std::remove(png.c_str());
    const CommandResult r = agv(std::string("sim --scenario ") + name + " --policy tentacle-rule --json --png " + png);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["outcome"], "success") << name;
    EXPECT_FALSE(j.contains("collision"));
    std::ifstream f(png, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(f)), {});
    ASSERT_GT(bytes.size(), 5000u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG");
  }
}

TEST(AgvSim, BadInputExitsTwoWithOneLine) {
  const std::string bad = std::string(AGV_TEST_TMP) + "/broken.yaml";
  std::ofstream(bad) << "aisle_width: 2\npath:\n  - [0, 0]\n  - {arc: {radius: 0, angle_deg: 90}}\nstart: {x: 0, y: 0}\n";
  CommandResult r = agv("sim --scenario " + bad);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("broken.yaml:4"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("path[1].arc.radius"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(agv("sim --scenario /no/such/file.yaml").exit_code, 2);
  EXPECT_EQ(agv("sim --scenario paper-straight --policy teleport").exit_code, 2);
  EXPECT_EQ(agv("sim").exit_code, 2);
  EXPECT_EQ(agv("frobnicate").exit_code, 2);
  EXPECT_EQ(agv("sim --scenario paper-straight --png /no/such/dir/x.png").exit_code, 2);
  const CommandResult traffic = agv("drive --ros2 --traffic sideways");
  EXPECT_EQ(traffic.exit_code, 2);
  EXPECT_NE(traffic.err.find("--traffic"), std::string::npos) << traffic.err;
}

TEST(AgvSim, RandomScenarioIsSeeded) {
  const CommandResult a = agv("sim --scenario random --seed 5 --json");
  const CommandResult b = agv("sim --scenario random --seed 5 --json");
  const CommandResult c = agv("sim --scenario random --seed 6 --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
}

const std::string kNode = "/usr/share/libonnx-testdata/data/node/";

TEST(AgvOnnx, CheckDescribesAValidModelAndRefusesOthers) {
  const CommandResult ok = agv("onnx check " + kNode + "test_gemm_default_matrix_bias/model.onnx --json");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const auto j = nlohmann::json::parse(ok.out);
  EXPECT_EQ(j["inputs"].size(), 3u);
  EXPECT_EQ(j["outputs"][0]["shape"], nlohmann::json::parse("[3, 4]"));
  EXPECT_EQ(j["operators"], nlohmann::json::parse("[\"Gemm\"]"));
  const CommandResult text = agv("onnx check " + kNode + "test_relu/model.onnx");
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("operators: Relu"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("parameters: 0"), std::string::npos) << text.out;
  const CommandResult bad = agv("onnx check /etc/hostname");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("not an ONNX model"), std::string::npos) << bad.err;
  const CommandResult unsupported = agv("onnx check /usr/share/libonnx-testdata/data/pytorch-converted/test_Conv2d/model.onnx");
  EXPECT_EQ(unsupported.exit_code, 2);
  EXPECT_NE(unsupported.err.find("unsupported operator 'Conv'"), std::string::npos) << unsupported.err;
}

TEST(AgvOnnx, RunComparesWithExpectedOutputs) {
  const std::string d = kNode + "test_gemm_transposeB/";
  const std::string ins = " --input " + d + "test_data_set_0/input_0.pb --input " + d + "test_data_set_0/input_1.pb --input " + d +
                          "test_data_set_0/input_2.pb";
  const CommandResult ok = agv("onnx run " + d + "model.onnx" + ins + " --expect " + d + "test_data_set_0/output_0.pb --json");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const auto j = nlohmann::json::parse(ok.out);
  EXPECT_TRUE(j["match"].get<bool>());
  EXPECT_EQ(j["outputs"][0]["data"].size(), 12u);
  // Another case's expected output does not match: exit 1.
  const std::string other = kNode + "test_gemm_beta/test_data_set_0/output_0.pb";
  EXPECT_EQ(agv("onnx run " + d + "model.onnx" + ins + " --expect " + other).exit_code, 1);
  EXPECT_EQ(agv("onnx run " + d + "model.onnx --input " + d + "test_data_set_0/input_0.pb").exit_code, 2);  // too few inputs
}

TEST(AgvBench, RuntimeJsonHasTheNamedCounters) {
  const CommandResult r = agv("bench runtime --json --min-time 0.01 --benchmark-args=--benchmark_filter=48-64-64-4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::set<std::string> names;
  for (const auto& b : j["benchmarks"]) {
    names.insert(b["name"].get<std::string>());
    for (const char* c : {"p50_us", "p99_us", "allocs_per_call"}) EXPECT_TRUE(b.contains(c)) << b.dump();
    EXPECT_EQ(b["allocs_per_call"].get<double>(), 0.0) << b["name"];
  }
  EXPECT_TRUE(names.count("forward/48-64-64-4"));
  EXPECT_TRUE(names.count("eigen_baseline/48-64-64-4"));
}

TEST(AgvBench, TheRuntimeSuiteKeepsItsStableNames) {
  const CommandResult r = agv("bench runtime --benchmark-args=--benchmark_list_tests=true");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"forward/48-64-64-4", "forward/48-128-128-4", "forward/64-256-256-4", "eigen_baseline/48-128-128-4",
                           "forward/batch32/48-128-128-4", "decide/360", "decide/360/turn", "decide/360/long-route"})
    EXPECT_NE(r.out.find(std::string(name) + "\n"), std::string::npos) << name << " is gone from:\n" << r.out;
}

// AGV_MAX_CPU_ISA caps the kernels a process picks: under "avx2" the AVX-512
// ones are not offered, under "portable" neither are AVX2's, and a typo stops
// a model from loading with a message that names it.
TEST(AgvBench, AgvMaxCpuIsaCapsTheKernelsAndATypoIsRefused) {
  const CommandResult capped = agv_with_env("AGV_MAX_CPU_ISA=portable", "bench runtime --benchmark-args=--benchmark_list_tests=true");
  ASSERT_EQ(capped.exit_code, 0) << capped.err;
  EXPECT_NE(capped.out.find("forward/48-128-128-4/portable\n"), std::string::npos) << capped.out;
  EXPECT_EQ(capped.out.find("forward/48-128-128-4/avx2\n"), std::string::npos) << capped.out;
  EXPECT_EQ(capped.out.find("forward/48-128-128-4/avx512\n"), std::string::npos) << capped.out;
  const CommandResult typo = agv_with_env("AGV_MAX_CPU_ISA=avx3", "eval --planner drl --suite paper-straight");
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_NE(typo.err.find("AGV_MAX_CPU_ISA 'avx3': expected avx512, avx2 or portable"), std::string::npos) << typo.err;
}

TEST(AgvTrain, SigtermCheckpointsExportsAndExitsCleanly) {
  const std::string out = std::string(AGV_TEST_TMP) + "/train_sigterm";
  std::filesystem::remove_all(out);
  const std::string cfg = std::string(AGV_TEST_SRC) + "/learn/tiny.yaml";
  // Start a long run in the background, stop it with SIGTERM after 3 s.
  const std::string cmd = "timeout -s TERM 3 " + std::string(AGV_BIN) + " train --config " + cfg + " --out " + out +
                          " --minutes 10 --threads 2 --json > " + out + ".json 2>/dev/null; echo $? > " + out + ".rc";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream rc(out + ".rc");
  int code = -1;
  rc >> code;
  EXPECT_EQ(code, 124) << "timeout(1) reports 124 when it had to signal; the trainer must then exit 0 on its own";
  std::ifstream js(out + ".json");
  const auto j = nlohmann::json::parse(js);
  EXPECT_GT(j["updates"].get<long>(), 0);
  EXPECT_TRUE(std::filesystem::exists(out + "/checkpoint.bin"));
  EXPECT_TRUE(std::filesystem::exists(out + "/actor.onnx"));
  // And it resumes from there.
  const CommandResult again = agv("train --config " + cfg + " --out " + out + " --threads 2 --resume --steps " +
                                  std::to_string(j["updates"].get<long>() + 20) + " --json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["updates"].get<long>(), j["updates"].get<long>() + 20);
  EXPECT_NE(again.err.find("resumed at"), std::string::npos);
}

TEST(AgvTrain, BadConfigExitsTwo) {
  EXPECT_EQ(agv("train --config /etc/hostname --out /tmp/x").exit_code, 2);
  EXPECT_EQ(agv("train --out").exit_code, 2);
}

TEST(AgvEval, AllPlannersOnASuiteKeyedByPlanner) {
  const CommandResult r = agv("eval --planner all --suite paper-straight --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* p : {"drl", "drl+shield", "tentacle-rule", "apf"}) {
    ASSERT_TRUE(j.contains(p)) << p;
    EXPECT_EQ(j[p]["episodes"], 1);
    EXPECT_EQ(j[p]["outcome"], "success") << p;
    for (const char* k : {"success_rate", "collision_rate", "edge_rate", "timeout_rate", "mean_max_lateral_m", "mean_rms_lateral_m",
                          "mean_min_clearance_m", "mean_curvature_change", "mean_rms_jerk", "decision_p50_us", "decision_p99_us"})
      EXPECT_TRUE(j[p].contains(k)) << p << " " << k;
  }
  const CommandResult one = agv("eval --scenario random --straight --episodes 20 --json");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(nlohmann::json::parse(one.out)["planner"], "drl");
  const std::string csv = std::string(AGV_TEST_TMP) + "/eval.csv";
  ASSERT_EQ(agv("eval --planner tentacle-rule --suite narrow-passage --episodes 5 --csv " + csv).exit_code, 0);
  std::ifstream in(csv);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header.rfind("suite,planner,episodes,success_rate", 0), 0u) << header;
  EXPECT_EQ(row.rfind("narrow-passage,tentacle-rule,5,", 0), 0u) << row;
  EXPECT_EQ(agv("eval --suite nowhere").exit_code, 2);
  EXPECT_EQ(agv("eval --model /etc/hostname").exit_code, 2);
}

// The fields of a CSV line without quoted fields (a random suite's rows hold no comma).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

TEST(AgvEval, TheEpisodesCsvAgreesWithTheSummaryAndPickReplaysOneEpisode) {
  const std::string csv = std::string(AGV_TEST_TMP) + "/episodes.csv";
  const CommandResult r = agv("eval --planner all --suite random-dynamic --episodes 6 --seed 1 --json --episodes-csv " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  ASSERT_EQ(header, "suite,planner,episode,scenario,outcome,contact,at_fault,steps,time_s,min_clearance_m,rms_lateral_m,nearest_at_end,gap_at_end_m,"
                    "agents_driven,agents_arrived,agents_at_fault,contact_bearing_deg,speed_at_contact_mps,agv_planners");
  std::map<std::string, int> successes, rows;
  std::vector<std::vector<std::string>> lines;
  for (std::string line; std::getline(in, line);) {
    const auto f = csv_fields(line);
    ASSERT_EQ(f.size(), 19u) << line;
    EXPECT_EQ(f[13], "1") << "random-dynamic has one AGV that drives itself: " << line;
    EXPECT_TRUE(f[18] == "tentacle-rule" || f[18] == "drl") << "its planner is the rule or the shipped model: " << line;
    EXPECT_LE(std::stoi(f[14]), 1) << line;
    EXPECT_LE(std::stoi(f[15]), 1) << line;
    EXPECT_EQ(f[0], "random-dynamic");
    EXPECT_EQ(f[2], std::to_string(rows[f[1]]++)) << "episodes in scenario order: " << line;
    EXPECT_TRUE(f[4] == "success" || f[4] == "collision" || f[4] == "edge" || f[4] == "timeout") << line;
    EXPECT_EQ(f[4] == "collision" || f[4] == "edge", !f[5].empty()) << "a contact is named exactly when one ended the episode: " << line;
    EXPECT_EQ(f[5].empty(), f[16].empty() && f[17].empty()) << "a contact has its bearing and the ego's speed: " << line;
    if (!f[16].empty()) {
      EXPECT_LE(std::abs(std::stod(f[16])), 180.0) << line;
      if (f[6] == "1") {
        EXPECT_NE(std::stod(f[17]), 0.0) << "a standing AGV is never at fault: " << line;
      }
    }
    successes[f[1]] += f[4] == "success";
    lines.push_back(f);
  }
  for (const char* p : {"drl", "drl+shield", "tentacle-rule", "apf"}) {
    EXPECT_EQ(rows[p], 6) << p;
    EXPECT_DOUBLE_EQ(summary[p]["success_rate"].get<double>(), successes[p] / 6.0) << p;
  }
  // --pick runs one row's scenario again: the same outcome after the same steps.
  for (const auto& f : lines) {
    if (f[1] != "drl+shield") continue;
    const CommandResult one = agv("eval --planner drl+shield --suite random-dynamic --episodes 6 --seed 1 --json --pick " + f[2]);
    ASSERT_EQ(one.exit_code, 0) << one.err;
    const auto j = nlohmann::json::parse(one.out);
    EXPECT_EQ(j["outcome"], f[4]) << f[2];
    EXPECT_EQ(std::to_string(j["steps"].get<int>()), f[7]) << f[2];
  }
  // A suite named by a file whose name holds a comma: the field is quoted.
  const std::string odd = std::string(AGV_TEST_TMP) + "/aisle,one.yaml";
  std::filesystem::copy_file(AGV_TEST_SRC "/../trainer/scenarios/paper-straight.yaml", odd, std::filesystem::copy_options::overwrite_existing);
  ASSERT_EQ(agv_exec({"eval", "--planner", "tentacle-rule", "--suite", odd, "--episodes-csv", csv}).exit_code, 0);
  std::ifstream quoted(csv);
  std::string line;
  std::getline(quoted, line);
  std::getline(quoted, line);
  EXPECT_EQ(line.rfind("\"" + odd + "\",tentacle-rule,0,", 0), 0u) << line;
  const CommandResult beyond = agv("eval --suite random-dynamic --episodes 6 --pick 6");
  EXPECT_EQ(beyond.exit_code, 2);
  EXPECT_NE(beyond.err.find("the suite has 6 scenarios (0..5)"), std::string::npos) << beyond.err;
}

// `agv ARGS FILE` is refused with `message` before anything runs, and FILE
// (removed first) is not written.
void expect_refused_before_writing(const std::string& args, const std::string& file, const std::string& message) {
  std::filesystem::remove(file);
  const CommandResult r = agv(args + " " + file);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(file));
}

// --fleet runs the AGVs that drive themselves on after the ego's success:
// the ego's own figures stay as they were, the fleet's share comes beside them.
TEST(AgvEval, FleetRunsTheOthersOnAndKeepsTheEgosFigures) {
  const CommandResult plain = agv("eval --planner drl+shield --suite multi-agv --episodes 6 --seed 1 --json");
  const CommandResult fleet = agv("eval --planner drl+shield --suite multi-agv --episodes 6 --seed 1 --json --fleet");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  ASSERT_EQ(fleet.exit_code, 0) << fleet.err;
  const auto p = nlohmann::json::parse(plain.out), f = nlohmann::json::parse(fleet.out);
  for (const char* k : {"success_rate", "timeout_rate", "collision_rate", "mean_steps", "mean_rms_lateral_m"}) EXPECT_EQ(p[k], f[k]) << k;
  EXPECT_EQ(p["fleet_arrival_rate"].get<double>(), -1.0) << "no fleet's run: not applicable";
  const double share = f["fleet_arrival_rate"].get<double>();
  EXPECT_GE(share, 0.0);
  EXPECT_LE(share, 1.0);
  EXPECT_GE(f["agents_arrival_rate"].get<double>(), p["agents_arrival_rate"].get<double>()) << "the others drive on: no fewer arrive";
}

TEST(AgvEval, APictureIsOfOneScenario) {
  const std::string png = std::string(AGV_TEST_TMP) + "/eval_one.png";
  expect_refused_before_writing("eval --planner tentacle-rule --suite random-static --episodes 3 --png", png, "--png needs a single-scenario suite");
  ASSERT_EQ(agv("eval --planner all --suite random-static --episodes 3 --pick 1 --png " + png).exit_code, 0);
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
}

TEST(AgvEval, AVideoOfOneEpisodeOfOnePlanner) {
  const std::string video = std::string(AGV_TEST_TMP) + "/eval.avi";
  expect_refused_before_writing("eval --planner all --suite paper-straight --video", video, "--video needs one scenario");
  ASSERT_EQ(agv("eval --planner tentacle-rule --suite random-dynamic --episodes 4 --pick 2 --video " + video).exit_code, 0);
  std::ifstream in(video, std::ios::binary);
  std::string riff(4, '\0');
  in.read(riff.data(), 4);
  EXPECT_EQ(riff, "RIFF");
  EXPECT_GT(std::filesystem::file_size(video), 10000u);
}

// --decisions-csv: one row per decision of one episode, saying why it drove
// or stood, and what the scan left free.
TEST(AgvEval, ADecisionsCsvSaysWhyEveryStepDroveOrStood) {
  const std::string csv = std::string(AGV_TEST_TMP) + "/decisions.csv";
  expect_refused_before_writing("eval --planner drl+shield --suite random-static --episodes 3 --decisions-csv", csv,
                                "--decisions-csv needs one scenario");
  const CommandResult r = agv("eval --planner drl+shield --scenario paper-straight --json --decisions-csv " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const int steps = static_cast<int>(nlohmann::json::parse(r.out)["mean_steps"].get<double>());
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "planner,step,time_s,x,y,theta_rad,speed_mps,curvature_per_m,tentacle,reason,shield_intervened,free_ds_m,best_free_ds_m,nearest_return_m");
  const std::set<std::string> reasons{"driving", "shield_stop", "policy_stop", "recovery", "backing_up", "giving_way", "arrived", "off_path", "bad_input"};
  std::map<std::string, int> seen;
  int rows = 0, blocked_ahead = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    ASSERT_EQ(f.size(), 14u) << line;
    EXPECT_EQ(std::stoi(f[1]), rows++);
    EXPECT_EQ(reasons.count(f[9]), 1u) << f[9];
    ++seen[f[9]];
    const double speed = std::stod(f[6]), free_ds = std::stod(f[11]), best = std::stod(f[12]);
    if (f[9] == "shield_stop" || f[9] == "policy_stop") {
      EXPECT_EQ(speed, 0.0) << line;
    }
    if (f[9] == "driving") {
      EXPECT_GT(speed, 0.0) << line;
    }
    EXPECT_LE(free_ds, best + 1e-9) << "the longest free length is over the whole family: " << line;
    blocked_ahead += free_ds < 1.5;
  }
  EXPECT_EQ(rows, steps) << "a row per decision";
  EXPECT_GT(seen["driving"], 100);
  EXPECT_GT(blocked_ahead, 0) << "the paper's obstacles stand in D_s at some decisions";
  ASSERT_EQ(agv("eval --planner tentacle-rule --scenario paper-straight --decisions-csv " + csv).exit_code, 0);
  std::ifstream rule(csv);
  std::getline(rule, line);
  std::getline(rule, line);
  EXPECT_NE(line.find("tentacle-rule,0,0,"), std::string::npos) << line;
  EXPECT_NE(line.find(",-,"), std::string::npos) << "a baseline gives no reason: " << line;
}

TEST(AgvFigures, AFolderNameWithQuotesAndSemicolonsIsJustAName) {
  // Once a shell command was built from --out: a quote ended the name and
  // whatever followed ran. The name must reach the file system as it is.
  const std::filesystem::path tmp = std::filesystem::path(AGV_TEST_TMP) / "figures_quoted";
  std::filesystem::remove_all(tmp);
  const std::filesystem::path canary = tmp / "INJECTED";
  const std::filesystem::path out = tmp / ("it's; touch " + canary.string() + "; echo '\"x\"");
  const CommandResult r = agv_exec({"figures", "--out", out.string(), "--episodes", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out / "fig4_paper_straight.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "fig5_paper_turn.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "success_vs_density.png"));
  EXPECT_FALSE(std::filesystem::exists(canary)) << "a shell ran part of the folder name";
}

// Time to quality from runs' metrics.csv: each run's first time at the target,
// the median counting a run that never got there as the slowest.
TEST(AgvCurves, TimesEachRunToTheTargetAndDrawsTheCurves) {
  const std::filesystem::path tmp = std::filesystem::path(AGV_TEST_TMP) / "curves";
  std::filesystem::remove_all(tmp);
  const std::string header = "wall_s,env_steps,episodes,updates,updates_per_s,sigma,reward_100,success_100,critic_loss,actor_q,eval_success\n";
  auto write_run = [&](const std::string& name, const std::vector<std::pair<double, double>>& rows) {
    std::filesystem::create_directories(tmp / name);
    std::ofstream out(tmp / name / "metrics.csv");
    out << header;
    for (const auto& [t, s] : rows) out << t << ",0,0,0,0,0.4,0,0,0,0," << s << "\n";
  };
  write_run("a", {{10, 0.0}, {100, 0.5}, {200, 0.96}, {300, 0.9}});
  write_run("b", {{10, 0.0}, {150, 0.95}});
  write_run("c", {{10, 0.0}, {400, 0.8}});
  const CommandResult r = agv_exec({"curves", (tmp / "a").string(), (tmp / "b").string(), (tmp / "c").string(), "--target", "0.95",
                                    "--json", "--png", (tmp / "curves.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["runs"][0]["seconds_to_target"].get<double>(), 200.0);
  EXPECT_DOUBLE_EQ(j["runs"][1]["seconds_to_target"].get<double>(), 150.0);
  EXPECT_TRUE(j["runs"][2]["seconds_to_target"].is_null());
  EXPECT_DOUBLE_EQ(j["runs"][2]["best_success"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(j["median_seconds_to_target"].get<double>(), 200.0);  // 150, 200, never
  std::ifstream png(tmp / "curves.png", std::ios::binary);
  std::string magic(4, '\0');
  png.read(magic.data(), 4);
  EXPECT_EQ(magic.substr(1, 3), "PNG");
  // Two of three runs short of the target: no median. A file that is not a metrics.csv: a clear error.
  const CommandResult none = agv_exec({"curves", (tmp / "c").string(), (tmp / "c").string(), (tmp / "b").string(), "--json"});
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_TRUE(nlohmann::json::parse(none.out)["median_seconds_to_target"].is_null());
  std::ofstream(tmp / "c" / "metrics.csv") << "episode,reward\n1,2\n";
  const CommandResult bad = agv_exec({"curves", (tmp / "c").string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("not a metrics.csv"), std::string::npos) << bad.err;
}

// A vehicle's checks from the command line: the shipped model passes; one
// flipped bit in a weight (the file then signed or not, it does not matter)
// is refused with its reason; a stamped copy is renumbered, never overwritten.
TEST(AgvOnnx, TheContractCheckRefusesACorruptedWeightAndStampRenumbers) {
  const std::string shipped = std::string(AGV_TEST_SRC) + "/../models/agv_actor.onnx";
  const CommandResult ok = agv("onnx check " + shipped + " --contract --json");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const auto j = nlohmann::json::parse(ok.out);
  EXPECT_GE(j["checks"]["golden_pairs"].get<int>(), 8);
  std::ifstream in(shipped, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  bytes[bytes.size() / 2] ^= 0x01;  // inside fc1.weight: the graph's initializers fill the middle of the file
  const std::string bad = std::string(AGV_TEST_TMP) + "/corrupted_actor.onnx";
  std::ofstream(bad, std::ios::binary) << bytes;
  const CommandResult refused = agv("onnx check " + bad + " --contract");
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("refused (self_test_failed)"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("parameter digest"), std::string::npos) << refused.err;
  EXPECT_EQ(agv("onnx check " + bad).exit_code, 0) << "without --contract it is only an ONNX file";

  const std::string stamped = std::string(AGV_TEST_TMP) + "/stamped_actor_" + std::to_string(getpid()) + ".onnx";
  std::filesystem::remove(stamped);
  const CommandResult st = agv("onnx stamp " + shipped + " --out " + stamped + " --version 77");
  ASSERT_EQ(st.exit_code, 0) << st.err;
  EXPECT_NE(st.out.find("version 77"), std::string::npos) << st.out;
  const auto meta = nlohmann::json::parse(agv("onnx check " + stamped + " --contract --json").out)["metadata"];
  EXPECT_EQ(meta["agv.model_version"], "77");
  const CommandResult again = agv("onnx stamp " + shipped + " --out " + stamped);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("give --force"), std::string::npos) << again.err;
  EXPECT_EQ(agv("onnx stamp " + bad + " --out " + stamped + " --force").exit_code, 0)
      << "stamping re-exports the weights it reads: a digest is made, not checked";
  std::filesystem::remove(stamped);
}

// A moving scene as a video (MJPG .avi, one frame per step) and as a
// picture with every mover's track.
TEST(AgvSim, AMovingSceneBecomesAVideo) {
  const std::string dir = std::string(AGV_TEST_TMP) + "/video_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string scene = dir + "/crossing.yaml";
  std::ofstream(scene) << "aisle_width: 2.0\npath: [[0, 0], [10, 0]]\nstart: {x: 0.5, y: 0}\n"
                          "obstacles:\n  - {x: 5, y: 1.6, r: 0.3, path: [[5, -1.8]], speed: 1.0, start_time: 3}\n";
  const CommandResult r = agv("sim --scenario " + scene + " --video " + dir + "/episode.avi --png " + dir + "/episode.png");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("frames at 10 per second"), std::string::npos) << r.out;
  std::ifstream avi(dir + "/episode.avi", std::ios::binary);
  std::string head(12, '\0');
  avi.read(head.data(), 12);
  EXPECT_EQ(head.substr(0, 4), "RIFF");
  EXPECT_EQ(head.substr(8, 4), "AVI ");
  EXPECT_GT(std::filesystem::file_size(dir + "/episode.avi"), 20000u);
  EXPECT_FALSE(std::filesystem::exists(dir + "/episode.avi.partial.avi"));
  const CommandResult mp4 = agv("sim --scenario " + scene + " --video " + dir + "/episode.mp4");
  EXPECT_EQ(mp4.exit_code, 2);
  EXPECT_NE(mp4.err.find(".avi"), std::string::npos) << mp4.err;
  const CommandResult nowhere = agv("sim --scenario " + scene + " --video /nonexistent-dir/x.avi");
  EXPECT_NE(nowhere.exit_code, 0);
  EXPECT_NE(nowhere.err.find("cannot write video"), std::string::npos) << nowhere.err;
  std::filesystem::remove_all(dir);
}

TEST(AgvHelp, EverySubcommandHasHelp) {
  for (const char* sub : {"sim", "replay", "drive", "bench", "onnx", "onnx check", "onnx run", "onnx stamp", "train", "eval", "keygen", "push", "vehicle",
                          "fleet", "worker", "figures", "curves"}) {
    const CommandResult r = agv(std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find("--"), std::string::npos) << sub;
  }
}

}  // namespace

namespace {

// A CARMEN log the test draws: a 2 m corridor along x (walls at y = +-1) with
// a box ahead on the right, seen by a 180-beam, 1-degree SICK from the robot.
std::string drawn_carmen_log(int scans, bool broken) {
  std::string log = "# message formats defined: PARAM SYNC ODOM FLASER\nPARAM robot_frontlaser_offset 0.0 nohost 0\n";
  for (int k = 0; k < scans; ++k) {
    log += "ODOM 0 0 0 0 0 0 0.0 host 0.0\nFLASER 180";
    for (int i = 0; i < 180; ++i) {
      const double a = (-90.0 + i) * M_PI / 180.0, c = std::cos(a), s = std::sin(a);
      double r = 81.9;  // no return
      if (std::abs(s) > 1e-9) r = std::min(r, 1.0 / std::abs(s));          // the walls
      if (c > 0 && s < 0 && std::abs(2.5 / c * s + 0.5) < 0.3) r = std::min(r, 2.5 / c);  // the box face at x = 2.5
      log += ' ';
      log += broken && k == 2 && i == 7 ? std::string("1.5x") : std::to_string(r);  // a corrupt reading
    }
    log += " 0 0 0 " + std::to_string(0.05 * k) + " 0 0 " + std::to_string(0.1 * k) + " host " + std::to_string(0.1 * k) + "\n";
  }
  return log;
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = std::string(AGV_TEST_TMP) + "/" + name + "_" + std::to_string(getpid());
  std::ofstream(path) << text;
  return path;
}

TEST(AgvReplay, ACarmenLogGivesOneJsonLinePerScanAndASummary) {
  const std::string log = write_file("drawn.clf", drawn_carmen_log(12, false));
  const CommandResult r = agv("replay --scans " + log + " --json --unseen free");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::vector<nlohmann::json> lines;
  std::istringstream in(r.out);
  for (std::string l; std::getline(in, l);) lines.push_back(nlohmann::json::parse(l));
  ASSERT_EQ(lines.size(), 13u);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(lines[i]["i"], i);
    for (const char* key : {"curvature", "speed", "reason", "shield"}) EXPECT_TRUE(lines[i].contains(key)) << key;
  }
  const auto& sum = lines.back()["summary"];
  EXPECT_EQ(sum["scans"], 12);
  EXPECT_EQ(sum["errors"], 0);
  EXPECT_EQ(sum["unsafe"], 0);
  EXPECT_GT(sum["decide_p99_us"].get<double>(), 0.0);
  // A 180-degree scanner leaves the model's outer sectors unseen; read as occupied by default they stop it.
  EXPECT_EQ(sum["unseen_sectors"].size(), 4u);
  const CommandResult strict = agv("replay --scans " + log);
  EXPECT_EQ(strict.exit_code, 0) << strict.err;
  EXPECT_NE(strict.out.find("policy_stop"), std::string::npos) << strict.out;
}

TEST(AgvReplay, ACsvOfLaserScanFieldsReplaysToo) {
  std::string csv = "stamp,angle_min,angle_increment,range_min,range_max";
  for (int i = 0; i < 541; ++i) csv += ",r" + std::to_string(i);
  csv += "\n";
  for (int k = 0; k < 3; ++k) {
    csv += std::to_string(0.1 * k) + ",-2.35619449,0.00872664626,0.05,30";
    for (int i = 0; i < 541; ++i) csv += i == 100 ? ",nan" : i == 101 ? ",inf" : ",3.5";
    csv += "\n";
  }
  const CommandResult r = agv("replay --scans " + write_file("scans.csv", csv) + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto sum = nlohmann::json::parse(r.out.substr(r.out.rfind('\n', r.out.size() - 2) + 1))["summary"];
  EXPECT_EQ(sum["scans"], 3);
  EXPECT_EQ(sum["errors"], 0);
  EXPECT_TRUE(sum["unseen_sectors"].empty()) << "270 degrees cover the model's 240";
}

TEST(AgvReplay, ABrokenLogIsOneLineNamingFileAndLine) {
  const std::string log = write_file("broken.clf", drawn_carmen_log(4, true));
  const CommandResult r = agv("replay --scans " + log);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(log + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("FLASER"), std::string::npos) << r.err;
  const CommandResult odd = agv("replay --scans " + write_file("odd.clf", "FLASER 7 1 2 3 4 5 6 7 0 0 0 0 0 0 1.0 h 1.0\n"));
  EXPECT_EQ(odd.exit_code, 2);
  EXPECT_NE(odd.err.find("180, 360 and 361"), std::string::npos) << odd.err;
  EXPECT_EQ(agv("replay --scans " + write_file("empty.clf", "# nothing\n")).exit_code, 2);
}

// The real logs of ../shared/data/real/scans (Intel Research Lab, Freiburg
// 079): every scan decided, none in error, no moving decision unsafe.
TEST(AgvReplay, RealCarmenLogsFromSharedDataReplayWithoutErrorsOrUnsafeMoves) {
  const std::string dir = std::string(AGV_TEST_SRC) + "/../../shared/data/real/scans/";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no " << dir << ": the real logs are not part of the repository";
  for (const char* f : {"intel_corrected.clf", "fr079_corrected.clf"}) {
    const CommandResult r = agv("replay --scans " + dir + f + " --unseen free --json");
    EXPECT_EQ(r.exit_code, 0) << f << ": " << r.err;
    const auto sum = nlohmann::json::parse(r.out.substr(r.out.rfind('\n', r.out.size() - 2) + 1))["summary"];
    EXPECT_EQ(sum["errors"], 0) << f;
    EXPECT_EQ(sum["unsafe"], 0) << f;
    // Freiburg's corridors have returns closing in fast scan after scan
    // (people, doors), for which the shield holds its stops, ahead and at
    // the flanks: 39.4 % of its scans drive with the model shipped since
    // 2026-12-18, 40.1 % with the one before (49 % before the flank watch,
    // 70 % before the hold); Intel's 96-97 %.
    EXPECT_GT(sum["reasons"].value("driving", 0), 3 * sum["scans"].get<int>() / 8) << f << ": it drives through much of the corridors";
  }
}

}  // namespace

namespace {

// A 12 x 6 m hall at 0.05 m per pixel with a shelf in the middle, as a PGM
// written by hand and its map_server YAML; returns the YAML's path.
std::string drawn_hall() {
  const std::string dir = std::string(AGV_TEST_TMP) + "/hall_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const int w = 240, h = 120;
  std::string pgm = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  for (int row = 0; row < h; ++row)
    for (int col = 0; col < w; ++col) {
      const bool wall = row < 2 || col < 2 || row >= h - 2 || col >= w - 2;
      const bool shelf = col >= 80 && col < 160 && row >= 50 && row < 70;
      pgm += static_cast<char>(wall || shelf ? 0 : 254);
    }
  std::ofstream(dir + "/hall.pgm", std::ios::binary) << pgm;
  std::ofstream(dir + "/hall.yaml") << "image: hall.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  return dir + "/hall.yaml";
}

TEST(AgvMap, SimDrivesAPlannedRouteAndEvalGivesEveryEvalKey) {
  const std::string map = drawn_hall();
  const std::string png = std::string(AGV_TEST_TMP) + "/hall_route.png";
  std::filesystem::remove(png);
  // Round the shelf: from its left to its right, below it.
  const CommandResult sim = agv("sim --map " + map + " --from 1.5,1.5 --to 10.5,1.5 --json --png " + png);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_EQ(nlohmann::json::parse(sim.out)["outcome"], "success") << sim.out.substr(0, 300);
  EXPECT_TRUE(std::filesystem::exists(png));
  const CommandResult eval = agv("eval --map " + map + " --planner all --episodes 6 --seed 3 --json");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const auto j = nlohmann::json::parse(eval.out);
  const CommandResult suite = agv("eval --planner tentacle-rule --suite random-static --episodes 2 --json");
  ASSERT_EQ(suite.exit_code, 0) << suite.err;
  const auto every_eval = nlohmann::json::parse(suite.out);
  for (const char* p : {"drl", "drl+shield", "tentacle-rule", "apf"}) {
    ASSERT_TRUE(j.contains(p)) << p;
    EXPECT_EQ(j[p]["episodes"], 6);
    for (const auto& [key, value] : every_eval.items()) {
      if (key != "planner" && key != "suite") {
        EXPECT_TRUE(j[p].contains(key)) << p << " lacks " << key;
      }
    }
  }
  EXPECT_EQ(j["tentacle-rule"]["static_collision_rate"], 0.0);
  EXPECT_EQ(agv("eval --map " + map + " --suite random-static").exit_code, 2);
}

}  // namespace
