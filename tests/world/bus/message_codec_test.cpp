// The wire format: every message type round-trips, the layout rule the decoder relies on holds,
// and bad bytes give one clear error, never a crash or a huge allocation.
#include "world/bus/message_codec.hpp"

#include "maps/error.hpp"
#include "tests/support/sample_messages.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace swarmbuild {
namespace {

using support::sampleSiteSet;
using support::sampleStatus;

template <class T>
T roundTrip(const T& m) {
  const Message message = m;
  const std::vector<uint8_t> bytes = encodeMessage(message);
  return std::get<T>(decodeMessage(channelOf(message), bytes));
}

std::string decodeError(std::string_view channel, const std::vector<uint8_t>& bytes) {
  try {
    decodeMessage(channel, bytes);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

void putBigEndian32(std::vector<uint8_t>& bytes, std::size_t offset, uint32_t v) {
  for (int i = 0; i < 4; ++i) bytes[offset + i] = static_cast<uint8_t>(v >> (24 - 8 * i));
}

TEST(MessageCodecTest, EveryTypeRoundTrips) {
  const PlacementReport report{123, "robot-7", 42, {3, -4, 5}, 11};
  EXPECT_EQ(roundTrip(report), report);

  const SiteSet sites = sampleSiteSet();
  const SiteSet s = roundTrip(sites);
  EXPECT_EQ(s.utime, sites.utime);
  EXPECT_EQ(s.epoch, sites.epoch);
  EXPECT_EQ(s.seed, sites.seed);
  EXPECT_EQ(s.targetVersion, 1);
  EXPECT_EQ(s.assembled, 20);
  EXPECT_EQ(s.remaining, 12);
  EXPECT_EQ(s.status, PlanStatus::kOk);
  EXPECT_EQ(s.samples, 40);
  EXPECT_EQ(s.failedSamples, 2);
  EXPECT_EQ(s.candidates, 9);
  ASSERT_EQ(s.sites.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(s.sites[i].cell, sites.sites[i].cell);
    EXPECT_EQ(s.sites[i].configuration, sites.sites[i].configuration);
    EXPECT_EQ(s.sites[i].count, sites.sites[i].count);
    EXPECT_EQ(s.sites[i].totalCost, sites.sites[i].totalCost);  // exact: doubles travel as bits
    EXPECT_EQ(s.sites[i].totalCostSquared, sites.sites[i].totalCostSquared);
  }
  EXPECT_TRUE(s.estimate.valid);
  EXPECT_EQ(s.estimate.expected, 30.5);
  EXPECT_EQ(s.estimate.gammaHigh, 41.0);

  const PlannerStatus status = sampleStatus();
  const PlannerStatus t = roundTrip(status);
  EXPECT_EQ(t.state, NodeState::kDead);
  EXPECT_EQ(t.node, "planner-a");
  EXPECT_EQ(t.detail, status.detail);
  EXPECT_EQ(t.epoch, 17);
  EXPECT_EQ(t.planner.samples, 12);
  EXPECT_EQ(t.planner.sites, 3);
  EXPECT_EQ(t.planner.heuristic, SiteHeuristic::kMost);
  EXPECT_EQ(t.planner.siteSafety, SiteSafety::kNone);
  EXPECT_EQ(t.lease, 300'000'000);
  EXPECT_EQ(t.rates.name, "case2");
  EXPECT_EQ(t.rates.expected[1], 100);
  EXPECT_EQ(t.seed, status.seed);
  EXPECT_EQ(t.reports, status.reports);
  EXPECT_EQ(t.held, 1);
  EXPECT_EQ(t.offTarget, 3);
  EXPECT_EQ(t.changesRefused, 5);

  const TargetChange target{5, TargetKind::kInForce, 3, "tower", {{0, 0, 0}, {0, 0, 1}}};
  const TargetChange u = roundTrip(target);
  EXPECT_EQ(u.kind, TargetKind::kInForce);
  EXPECT_EQ(u.version, 3);
  EXPECT_EQ(u.source, "tower");
  EXPECT_EQ(u.cells, target.cells);

  const RateUpdate rates{6, {"custom", {2.5, 3.5, 4.5}}};
  const RateUpdate v = roundTrip(rates);
  EXPECT_EQ(v.rates.name, "custom");
  EXPECT_EQ(v.rates.expected, rates.rates.expected);

  const Census census{7, "survey", {{1, 2, 0}}};
  const Census w = roundTrip(census);
  EXPECT_EQ(w.source, "survey");
  EXPECT_EQ(w.cells, census.cells);

  const RobotState robot{8, "r1", RobotMode::kCarrying, {1, 1, 1}, true, {2, 2, 0}, 4, 9};
  const RobotState x = roundTrip(robot);
  EXPECT_EQ(x.robot, "r1");
  EXPECT_EQ(x.mode, RobotMode::kCarrying);
  EXPECT_EQ(x.position, robot.position);
  EXPECT_TRUE(x.carrying);
  EXPECT_EQ(x.goal, robot.goal);
  EXPECT_EQ(x.siteEpoch, 4);
  EXPECT_EQ(x.deposits, 9);

  const FaultEvent fault{9, FaultKind::kDepositFailed, "r1", {2, 2, 0}, "site taken"};
  const FaultEvent y = roundTrip(fault);
  EXPECT_EQ(y.kind, FaultKind::kDepositFailed);
  EXPECT_EQ(y.cell, fault.cell);
  EXPECT_EQ(y.detail, "site taken");

  for (ReportOutcome outcome :
       {ReportOutcome::kApplied, ReportOutcome::kConflict, ReportOutcome::kHeld,
        ReportOutcome::kDuplicate, ReportOutcome::kAlreadyFull, ReportOutcome::kNotInTarget,
        ReportOutcome::kMalformed}) {
    const PlacementAck ack{10, "module-3", 42, {3, -4, 5}, outcome};
    EXPECT_EQ(roundTrip(ack), ack) << toString(outcome);
  }
}

TEST(MessageCodecTest, EncodingIsDeterministic) {
  const Message m = sampleSiteSet();
  EXPECT_EQ(encodeMessage(m), encodeMessage(m));
}

TEST(MessageCodecTest, EmptyAndLongFieldsRoundTrip) {
  // Empty strings and arrays, and long ones: the decoder's shape check must follow the fields.
  EXPECT_EQ(roundTrip(PlacementReport{0, "", 0, {}, -1}).reporter, "");
  EXPECT_TRUE(roundTrip(Census{}).cells.empty());
  EXPECT_TRUE(roundTrip(SiteSet{}).sites.empty());
  const std::string longName(5000, 'x');
  EXPECT_EQ(roundTrip(FaultEvent{1, FaultKind::kMessageLost, longName, {}, longName}).detail,
            longName);
  std::vector<Cell> many;
  for (int i = 0; i < 3000; ++i) many.push_back({i, 0, 0});
  EXPECT_EQ(roundTrip(TargetChange{1, TargetKind::kRequest, -1, longName, many}).cells, many);
  PlannerStatus status = sampleStatus();
  status.target = longName;
  status.detail = "";
  EXPECT_EQ(roundTrip(status).target, longName);
  RobotState robot;
  robot.robot = longName;
  EXPECT_EQ(roundTrip(robot).robot, longName);
  EXPECT_EQ(roundTrip(RateUpdate{1, {longName, {1, 2, 3}}}).rates.name, longName);
  EXPECT_EQ(roundTrip(PlacementAck{}).reporter, "");
  EXPECT_EQ(roundTrip(PlacementAck{1, longName, 2, {}, ReportOutcome::kHeld}).reporter, longName);
}

TEST(MessageCodecTest, BadBytesGiveOneClearError) {
  const std::vector<uint8_t> report = encodeMessage(PlacementReport{1, "r", 1, {0, 0, 0}, -1});
  EXPECT_NE(decodeError(channels::kPlacement, {1, 2, 3}).find("3 bytes: too short"),
            std::string::npos);
  EXPECT_NE(decodeError(channels::kPlacement, {}).find("0 bytes: too short"), std::string::npos);

  // Another type on the channel (or another version of the types).
  const std::string wrongType = decodeError(channels::kSites, report);
  EXPECT_NE(wrongType.find("SWARMBUILD_SITES: not a swarmbuild_v1.site_set_t: fingerprint"),
            std::string::npos)
      << wrongType;

  // Truncated, and bytes left over.
  std::vector<uint8_t> cut(report.begin(), report.end() - 3);
  EXPECT_NE(decodeError(channels::kPlacement, cut).find("SWARMBUILD_PLACEMENT: "),
            std::string::npos);
  std::vector<uint8_t> longer = report;
  longer.push_back(0);
  EXPECT_NE(decodeError(channels::kPlacement, longer).find("1 bytes left over"), std::string::npos);

  // String lengths lcm-gen's decoder would trust: 0 (it throws std::length_error), INT_MIN
  // (it reads 2 GB past the buffer), too long.
  std::vector<uint8_t> badString = report;
  const std::size_t reporterLength = 8 + 8 + 8 + 8 + 12;  // hash, utime, seq, epoch, cell
  for (uint32_t length : {0u, 0x80000000u, 0xFFFFFFFFu, 1000u}) {
    putBigEndian32(badString, reporterLength, length);
    EXPECT_NE(decodeError(channels::kPlacement, badString)
                  .find("SWARMBUILD_PLACEMENT: string length " +
                        std::to_string(static_cast<int32_t>(length)) +
                        " at byte 44: expected 1 "
                        "to 2"),
              std::string::npos)
        << decodeError(channels::kPlacement, badString);
  }

  // A huge or negative array length is refused before anything is allocated.
  std::vector<uint8_t> sites = encodeMessage(sampleSiteSet());
  putBigEndian32(sites, 16, 0x7FFFFFFF);
  EXPECT_NE(decodeError(channels::kSites, sites).find("array length 2147483647 does not fit the"),
            std::string::npos);
  putBigEndian32(sites, 16, 0xFFFFFFFF);
  EXPECT_NE(decodeError(channels::kSites, sites).find("array length -1"), std::string::npos);
  std::vector<uint8_t> census = encodeMessage(Census{1, "c", {{0, 0, 0}}});
  putBigEndian32(census, 16, 1000000);
  EXPECT_NE(decodeError(channels::kCensus, census).find("array length 1000000"), std::string::npos);

  // Values outside their range.
  SiteSet badSite = sampleSiteSet();
  badSite.sites[1].configuration = 7;
  EXPECT_EQ(decodeError(channels::kSites, encodeMessage(badSite)),
            "SWARMBUILD_SITES: site 1: configuration 7, expected 1, 2 or 3");
  EXPECT_EQ(decodeError("SWARMBUILD_NOPE", encodeMessage(sampleStatus())),
            "SWARMBUILD_NOPE: not a swarmbuild channel (expected one of SWARMBUILD_PLACEMENT, "
            "SWARMBUILD_SITES, SWARMBUILD_STATUS, SWARMBUILD_TARGET, SWARMBUILD_RATES, "
            "SWARMBUILD_CENSUS, SWARMBUILD_ROBOT_STATE, SWARMBUILD_FAULT, "
            "SWARMBUILD_PLACEMENT_ACK, SWARMBUILD_WORLD, SWARMBUILD_ROBOT_ROUTE)");
}

TEST(MessageCodecTest, AnAckWithAnUnknownOutcomeIsRefused) {
  std::vector<uint8_t> ack =
      encodeMessage(PlacementAck{1, "r", 1, {0, 0, 0}, ReportOutcome::kApplied});
  // The outcome is the last byte (hash, utime, reporter "r", seq, cell, outcome).
  ASSERT_EQ(ack.size(), 8u + 8 + (4 + 2) + 8 + 12 + 1);
  for (uint8_t value : {uint8_t{7}, uint8_t{0x7F}, uint8_t{0xFF}}) {
    ack.back() = value;
    EXPECT_EQ(decodeError(channels::kPlacementAck, ack),
              "SWARMBUILD_PLACEMENT_ACK: outcome " + std::to_string(static_cast<int8_t>(value)) +
                  ": expected 0 to 6");
  }
  ack.back() = 6;
  EXPECT_EQ(std::get<PlacementAck>(decodeMessage(channels::kPlacementAck, ack)).outcome,
            ReportOutcome::kMalformed);
  // A placement report is not an ack.
  const std::string wrongType = decodeError(
      channels::kPlacementAck, encodeMessage(PlacementReport{1, "r", 1, {0, 0, 0}, -1}));
  EXPECT_NE(wrongType.find("SWARMBUILD_PLACEMENT_ACK: not a swarmbuild_v1.placement_ack_t"),
            std::string::npos)
      << wrongType;
}

TEST(MessageCodecTest, TheAckChannelCarriesTheAckType) {
  EXPECT_TRUE(isSwarmbuildChannel(channels::kPlacementAck));
  EXPECT_EQ(lcmTypeOf(channels::kPlacementAck), "swarmbuild_v1.placement_ack_t");
  const Message ack = PlacementAck{77, "r", 1, {0, 0, 0}, ReportOutcome::kDuplicate};
  EXPECT_EQ(channelOf(ack), channels::kPlacementAck);
  EXPECT_EQ(utimeOf(ack), 77);
}

TEST(MessageCodecTest, NoByteStringCrashesTheDecoder) {
  // Every truncation and every single-byte corruption of every type: an Error or a message,
  // nothing else (the sanitizer build watches for the rest).
  const std::vector<Message> messages = {
      PlacementReport{1, "r", 1, {0, 0, 0}, -1},
      sampleSiteSet(),
      sampleStatus(),
      TargetChange{1, TargetKind::kRequest, -1, "t", {{0, 0, 0}, {1, 0, 0}}},
      RateUpdate{1, {"x", {1, 2, 3}}},
      Census{1, "c", {{0, 0, 0}}},
      RobotState{},
      FaultEvent{},
      PlacementAck{1, "r", 1, {0, 0, 0}, ReportOutcome::kNotInTarget},
      WorldRecord{1, LatticeWorld::kPlanar},
      RobotRoute{1,
                 "r",
                 RobotRoute::Kind::kRoute,
                 RobotRoute::Reason::kStep,
                 true,
                 {0, 0, 0},
                 {{0, 0, 0}, {1, 0, 0}},
                 {1, 1}}};
  int decoded = 0, refused = 0;
  for (const Message& m : messages) {
    const std::vector<uint8_t> bytes = encodeMessage(m);
    const std::string_view channel = channelOf(m);
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      const std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<long>(n));
      EXPECT_THROW(decodeMessage(channel, cut), Error);
    }
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      for (uint8_t value : {uint8_t{0x00}, uint8_t{0x7F}, uint8_t{0x80}, uint8_t{0xFF}}) {
        std::vector<uint8_t> bad = bytes;
        bad[i] = value;
        try {
          decodeMessage(channel, bad);
          ++decoded;
        } catch (const Error&) {
          ++refused;
        }
      }
    }
  }
  EXPECT_GT(decoded, 0);
  EXPECT_GT(refused, 0);
}

TEST(MessageCodecTest, TheWorldRecordRoundTripsAndRefusesAnUnknownWorld) {
  EXPECT_EQ(lcmTypeOf(channels::kWorld), "swarmbuild_v1.world_t");
  for (const LatticeWorld world :
       {LatticeWorld::k3d, LatticeWorld::kPlanar, LatticeWorld::k3dOpen}) {
    const Message record = WorldRecord{5, world};
    EXPECT_EQ(channelOf(record), channels::kWorld);
    EXPECT_EQ(std::get<WorldRecord>(decodeMessage(channels::kWorld, encodeMessage(record))),
              std::get<WorldRecord>(record));
  }
  std::vector<uint8_t> bytes = encodeMessage(WorldRecord{5, LatticeWorld::kPlanar});
  bytes.back() = 3;  // the world byte, after the hash and utime
  EXPECT_EQ(decodeError(channels::kWorld, bytes), "SWARMBUILD_WORLD: world 3: expected 0 to 2");
}

}  // namespace
}  // namespace swarmbuild
