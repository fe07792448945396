// `--world planar` as a user meets it: assemble, plan, check and async on the planar
// built-ins, placements in the plane with k in 1..3 meaning the substrate and the in-plane
// neighbours, replay --check of a planar run, and maps or commands the planar world refuses.
#include "tests/support/program_test.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace {

namespace fs = std::filesystem;

using swarmbuild::support::slurp;
using Result = swarmbuild::support::ProgramResult;

using PlanarCliTest = swarmbuild::support::ProgramTest;

struct Placement {
  int x, y, z, k;
};

// The rows of placements.csv (step,t,x,y,z,k,stage).
std::vector<Placement> readPlacements(const fs::path& file) {
  std::istringstream in(slurp(file));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "step,t,x,y,z,k,stage");
  std::vector<Placement> out;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
    EXPECT_EQ(fields.size(), 7u) << line;
    if (fields.size() != 7) continue;
    out.push_back(
        {std::stoi(fields[2]), std::stoi(fields[3]), std::stoi(fields[4]), std::stoi(fields[5])});
  }
  return out;
}

TEST_F(PlanarCliTest, AssembleOnEachPlanarBuiltinStaysInThePlaneAndReplays) {
  for (const auto& [shape, cubes] : std::vector<std::tuple<std::string, std::size_t>>{
           {"disk", 129}, {"frame_post", 35}, {"comb", 55}}) {
    SCOPED_TRACE(shape);
    const fs::path out = dir_ / shape;
    const Result r =
        run("assemble --world planar --shape " + shape + " --quiet --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    const std::vector<Placement> placements = readPlacements(out / "placements.csv");
    ASSERT_EQ(placements.size(), cubes);
    // k is the substrate plus the in-plane neighbours already built, 1 to 3.
    std::set<std::tuple<int, int>> built;
    int seen[4] = {0, 0, 0, 0};
    for (const Placement& p : placements) {
      EXPECT_EQ(p.z, 0);
      int k = 1;
      for (const auto& [dx, dy] : {std::tuple{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        k += built.count({p.x + dx, p.y + dy}) != 0 ? 1 : 0;
      }
      EXPECT_EQ(p.k, k) << p.x << "," << p.y;
      EXPECT_GE(p.k, 1);
      EXPECT_LE(p.k, 3);
      if (p.k >= 1 && p.k <= 3) ++seen[p.k];
      built.insert({p.x, p.y});
    }
    EXPECT_GT(seen[2], 0);  // against a wall: every planar built-in has them
    const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
    EXPECT_EQ(summary["world"], "planar");
    EXPECT_EQ(summary["complete"], true);
    const Result replay = run("replay " + (out / "events.lcm").string() + " --check");
    EXPECT_EQ(replay.code, 0) << replay.out << replay.err;
    EXPECT_NE(replay.out.find("reproduced exactly"), std::string::npos) << replay.out;
  }
}

TEST_F(PlanarCliTest, TheFramesPostComesBeforeTheFrameCloses) {
  // The post's three cubes (3..5, 4) are placed while the frame still has a gap: some cell of
  // the frame comes after all of them, in every run.
  for (int seed = 1; seed <= 5; ++seed) {
    const fs::path out = dir_ / ("seed" + std::to_string(seed));
    const Result r = run("assemble --world planar --shape frame_post --quiet --seed " +
                         std::to_string(seed) + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    const std::vector<Placement> placements = readPlacements(out / "placements.csv");
    std::size_t lastPost = 0, lastFrame = 0;
    for (std::size_t i = 0; i < placements.size(); ++i) {
      const Placement& p = placements[i];
      const bool post = p.y == 4 && p.x >= 3 && p.x <= 5;
      (post ? lastPost : lastFrame) = i;
    }
    EXPECT_LT(lastPost, lastFrame) << "seed " << seed;
  }
}

TEST_F(PlanarCliTest, PlanCheckAndAsyncTakeThePlanarWorld) {
  const Result plan = run("plan --world planar --shape frame_post");
  ASSERT_EQ(plan.code, 0) << plan.err;
  const auto planJson = nlohmann::json::parse(plan.out);
  EXPECT_EQ(planJson["world"], "planar");
  for (const auto& c : planJson["candidates"]) EXPECT_EQ(c["z"], 0);

  const Result check = run("check --world planar --shape frame_post --json");
  ASSERT_EQ(check.code, 0) << check.err;
  const auto checkJson = nlohmann::json::parse(check.out);
  EXPECT_EQ(checkJson["world"], "planar");
  EXPECT_EQ(checkJson["admissible"], true);
  // Shut in within the plane once complete: the frame's inside less the post (7 x 7 - 3).
  EXPECT_EQ(checkJson["enclosed_empty_cells"], 46);
  const Result spatial = run("check --shape frame_post --json");
  ASSERT_EQ(spatial.code, 0) << spatial.err;
  EXPECT_EQ(nlohmann::json::parse(spatial.out)["enclosed_empty_cells"], 0);  // open above

  const fs::path out = dir_ / "async";
  const Result async =
      run("async --world planar --shape comb --robots 10 --quiet --out " + out.string());
  ASSERT_EQ(async.code, 0) << async.err;
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(summary["world"], "planar");
  EXPECT_EQ(summary["complete"], true);
  EXPECT_EQ(summary["invalid_placements"], 0);
  EXPECT_EQ(summary["dead_states"], 0);
}

TEST_F(PlanarCliTest, AMapAboveThePlaneIsRefusedWithOneLineAndExitCode2) {
  for (const char* command : {"assemble", "plan", "check", "async"}) {
    SCOPED_TRACE(command);
    const bool writes = std::string(command) == "assemble" || std::string(command) == "async";
    const Result r = run(std::string(command) + " --world planar --shape wall" +
                         (writes ? " --out " + (dir_ / "refused").string() : ""));
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err,
              "swarmbuild: error: wall: the cube at (0,0,1) is above z = 0: the planar world "
              "(--world planar) has one layer\n");
  }
  const Result bad = run("assemble --world flat --shape disk");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--world \"flat\": unknown world; expected 3d, planar or 3d-open"),
            std::string::npos)
      << bad.err;
  // The climbing robots of `swarm` and the planner service work in 3-D only.
  EXPECT_EQ(run("swarm --world planar --shape disk").code, 2);
  EXPECT_EQ(run("planner --world planar --shape disk").code, 2);
}

}  // namespace
