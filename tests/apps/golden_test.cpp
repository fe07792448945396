// Golden hashes (Box2D's determinism test): for fixed seeds, the SHA-256 of placements.csv and
// events.lcm of one run of each simulator, as the program writes them. A change that must
// change a run's outputs updates the hashes here in the same commit and says why in it; every
// other change keeps them.
#include "tests/support/program.hpp"
#include "tests/support/scratch_dir.hpp"

#include <gtest/gtest.h>
#include <openssl/evp.h>

#include <array>
#include <filesystem>
#include <ostream>
#include <string>

namespace {

namespace fs = std::filesystem;
using swarmbuild::support::runProgram;
using swarmbuild::support::ScratchDir;
using swarmbuild::support::slurp;

std::string sha256(const std::string& bytes) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int length = 0;
  EVP_Digest(bytes.data(), bytes.size(), digest.data(), &length, EVP_sha256(), nullptr);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 15];
  }
  return hex;
}

struct Golden {
  const char* name;
  const char* args;        ///< The run, less --out.
  const char* placements;  ///< SHA-256 of placements.csv.
  const char* events;      ///< SHA-256 of events.lcm.
};

// Names the run in test output instead of printing its bytes.
void PrintTo(const Golden& g, std::ostream* os) { *os << g.name; }

class GoldenTest : public ::testing::TestWithParam<Golden> {
 protected:
  ScratchDir scratch_{"golden"};
  fs::path dir_ = scratch_.path();
};

TEST_P(GoldenTest, OutputsKeepTheirHashes) {
  const Golden& g = GetParam();
  const fs::path out = dir_ / "run";
  const auto r = runProgram(std::string(g.args) + " --quiet --out " + out.string(), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string placements = slurp(out / "placements.csv");
  const std::string events = slurp(out / "events.lcm");
  ASSERT_GT(placements.size(), 100u);
  ASSERT_GT(events.size(), 1000u);
  EXPECT_EQ(sha256(placements), g.placements) << g.args;
  EXPECT_EQ(sha256(events), g.events) << g.args;
  // Every run's log rebuilds its planner: replay reproduces each site set and status.
  const auto replayed = runProgram(
      "replay " + (out / "events.lcm").string() + " --check --out " + (dir_ / "replayed").string(),
      dir_);
  EXPECT_EQ(replayed.code, 0) << g.args << "\n" << replayed.out << replayed.err;
}

TEST(TankGoldenTest, TrialsKeepTheirHash) {
  // The Box2D tank: trials.csv of a short Fig. 8 run (every trial's time to the microsecond).
  const ScratchDir scratch("golden_tank");
  const fs::path& dir = scratch.path();
  const auto r =
      runProgram("tank --trials 3 --seed 1 --quiet --out " + (dir / "run").string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string trials = slurp(dir / "run" / "trials.csv");
  ASSERT_GT(trials.size(), 100u);
  EXPECT_EQ(sha256(trials), "405318b0673a14e8d7a9bed9d930ae63c1d2b7e9ca01f97c45ad94b6f0db85d0");
}

TEST(Sha256, MatchesThePublishedTestVector) {
  // FIPS 180-2, appendix B.1: the test cannot pass with a broken digest.
  EXPECT_EQ(sha256("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

INSTANTIATE_TEST_SUITE_P(
    Runs, GoldenTest,
    ::testing::Values(Golden{"assemble_hand", "assemble --shape hand --seed 1",
                             "a199b24472b3b89b5ddf126dc1e25403e928bda394e78af6708dd46a3105b4e1",
                             "631eb72fd0271251488412c1f3e8a8832aef150d859f0453796646812142e5b4"},
                      Golden{"async_wall",
                             "async --shape wall --robots 50 --message-loss 0.2 --message-delay 2 "
                             "--duplication 0.1 --seed 1",

                             "3e7e5b9161094c46573b4347ade5ed60c668c26330894e7b722e8b6cac495e02",
                             "8af409891584fa85da4e5b03a8f2735021314290208268c4db256f1f577fde48"},
                      Golden{"swarm_hand",
                             "swarm --shape hand --robots 100 --controller nearest --seed 1",
                             "2d6fedd1a1268fda876c5367e450ce36faccc3699a8b583e8e7107a117f0026f",
                             "78ebad2c77c78fa82bf950f1aa2cf4e9280a495303577c8ccc28dcfb03716927"},
                      Golden{"swarm_hand_waiting", "swarm --shape hand --robots 100 --seed 1",
                             "cbd94877fec49f1842f74471b31b760fda0360d3e2e44a34067d4e4ff6c713ce",
                             "f97ab6bb2b7494fb6c1c790c680e0ec2e5979fc2344a56d716323bb9a8da4873"},
                      // The Box2D tank with its flow field: chaotic, so the last bit of phi shows.
                      Golden{"fluidic_frame_post", "fluidic --shape frame_post --seed 1",
                             "d8f8aa10fed0d85f17460544876d9adc40dcd5c0b66117a8d24e5e96f0603819",
                             "3b54d0a28cc1db6ecb87dbd39df038bffbc48a34df5af1ac65a335bd068b04ee"}),
    [](const ::testing::TestParamInfo<Golden>& run) { return std::string(run.param.name); });

}  // namespace
