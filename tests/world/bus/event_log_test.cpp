// Event logs: the standard LCM format (LCM's own reader reads ours), simulated timestamps,
// byte-identical for identical events, and damaged logs give one clear error.
#include "world/bus/event_log.hpp"
#include "tests/support/scratch_dir.hpp"

#include "maps/error.hpp"
#include "world/bus/message_codec.hpp"

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace swarmbuild {
namespace {

namespace fs = std::filesystem;

class EventLogTest : public ::testing::Test {
 protected:
  swarmbuild::support::ScratchDir scratch_{"log"};
  fs::path dir_ = scratch_.path();

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  static std::vector<uint8_t> bytesOf(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  static void writeBytes(const std::string& p, const std::vector<uint8_t>& bytes) {
    std::ofstream(p, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<long>(bytes.size()));
  }

  // Three events: a report, a census and raw bytes.
  void writeSample(const std::string& p) {
    EventLogWriter dut(p);
    dut.write(0, Census{0, "start", {}});
    dut.write(4'400'000, PlacementReport{4'400'000, "r", 1, {0, 0, 0}, 0});
    const std::vector<uint8_t> raw = {1, 2, 3};
    dut.write(5'000'000, "OTHER_CHANNEL", raw);
    EXPECT_EQ(dut.events(), 3);
  }

  static std::string readError(const std::string& p) {
    try {
      readEventLog(p);
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  }
};

TEST_F(EventLogTest, RoundTripsWithSimulatedTimestamps) {
  writeSample(path("a.lcm"));
  const EventLogContents contents = readEventLog(path("a.lcm"));
  ASSERT_EQ(contents.events.size(), 3u);
  EXPECT_EQ(contents.events[0].eventNumber, 0);
  EXPECT_EQ(contents.events[1].eventNumber, 1);
  EXPECT_EQ(contents.events[1].timestamp, 4'400'000);
  EXPECT_EQ(contents.events[1].channel, channels::kPlacement);
  const auto report =
      std::get<PlacementReport>(decodeMessage(channels::kPlacement, contents.events[1].data));
  EXPECT_EQ(report.reporter, "r");
  EXPECT_EQ(contents.events[2].channel, "OTHER_CHANNEL");
  EXPECT_EQ(contents.events[2].data, (std::vector<uint8_t>{1, 2, 3}));
}

TEST_F(EventLogTest, SameEventsSameBytes) {
  writeSample(path("a.lcm"));
  writeSample(path("b.lcm"));
  EXPECT_EQ(bytesOf(path("a.lcm")), bytesOf(path("b.lcm")));
}

TEST_F(EventLogTest, LcmsOwnReaderReadsIt) {
  writeSample(path("a.lcm"));
  lcm::LogFile oracle(path("a.lcm"), "r");
  ASSERT_TRUE(oracle.good());
  const lcm::LogEvent* e = oracle.readNextEvent();
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->channel, channels::kCensus);
  e = oracle.readNextEvent();
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->timestamp, 4'400'000);
  EXPECT_EQ(e->eventnum, 1);
  e = oracle.readNextEvent();
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->datalen, 3);
  EXPECT_EQ(oracle.readNextEvent(), nullptr);
}

TEST_F(EventLogTest, DamagedLogsGiveOneClearError) {
  writeSample(path("a.lcm"));
  const std::vector<uint8_t> good = bytesOf(path("a.lcm"));

  EXPECT_NE(readError(path("missing.lcm")).find("missing.lcm: no such event log"),
            std::string::npos);
  EXPECT_NE(readError(dir_.string()).find("not a file"), std::string::npos);

  writeBytes(path("text.lcm"), {'h', 'e', 'l', 'l', 'o', '\n'});
  EXPECT_NE(readError(path("text.lcm"))
                .find("text.lcm: byte 0: event 0: expected the LCM sync word 0xEDA1DA01, found "
                      "0x68656C6C (not an LCM event log, or a damaged one)"),
            std::string::npos)
      << readError(path("text.lcm"));

  std::vector<uint8_t> cut(good.begin(), good.end() - 2);
  writeBytes(path("cut.lcm"), cut);
  const std::string truncated = readError(path("cut.lcm"));
  EXPECT_NE(truncated.find(": event 2: truncated: the event needs"), std::string::npos)
      << truncated;
  // A reader that resumes after a crash may drop the incomplete tail instead.
  const EventLogContents dropped = readEventLog(path("cut.lcm"), TruncatedTail::kDrop);
  EXPECT_EQ(dropped.events.size(), 2u);
  EXPECT_GT(dropped.droppedTailBytes, 0u);

  std::vector<uint8_t> badChannel = good;
  badChannel[20] = 0x7F;  // channel length of event 0
  writeBytes(path("channel.lcm"), badChannel);
  EXPECT_NE(readError(path("channel.lcm")).find("event 0: channel length"), std::string::npos);

  std::vector<uint8_t> garbageTail = good;
  garbageTail.push_back(0x00);
  writeBytes(path("tail.lcm"), garbageTail);
  EXPECT_NE(readError(path("tail.lcm")).find("event 3: expected the LCM sync word"),
            std::string::npos);

  writeBytes(path("empty.lcm"), {});
  EXPECT_TRUE(readEventLog(path("empty.lcm")).events.empty());
}

TEST_F(EventLogTest, UnwritablePathIsAnError) {
  try {
    EventLogWriter dut(path("no/such/dir/events.lcm"));
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create the event log"), std::string::npos);
  }
}

}  // namespace
}  // namespace swarmbuild
