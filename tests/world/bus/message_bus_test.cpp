// The message bus over memq://: typed delivery, bad bytes delivered as errors (never thrown),
// handler exceptions surfacing from handle(), and no silent drops under load.
#include "world/bus/message_bus.hpp"

#include "maps/error.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace swarmbuild {
namespace {

TEST(MessageBusTest, DeliversTypedMessagesInOrder) {
  MessageBus dut("memq://");
  std::vector<PlacementReport> got;
  dut.subscribe(channels::kPlacement, [&](const Delivery& d) {
    ASSERT_NE(d.message, nullptr) << d.error;
    EXPECT_EQ(d.channel, channels::kPlacement);
    EXPECT_FALSE(d.bytes.empty());
    got.push_back(std::get<PlacementReport>(*d.message));
  });
  for (int i = 1; i <= 3; ++i) dut.publish(PlacementReport{i, "r", i, {i, 0, 0}, -1});
  dut.publish(Census{});  // nobody listens on this channel: memq drops it
  EXPECT_EQ(dut.drain(), 3);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[2].seq, 3);
  EXPECT_FALSE(dut.handle(0));
}

TEST(MessageBusTest, UndecodableBytesAreDeliveredWithTheReason) {
  MessageBus dut("memq://");
  std::string error;
  int calls = 0;
  dut.subscribe(channels::kPlacement, [&](const Delivery& d) {
    ++calls;
    EXPECT_EQ(d.message, nullptr);
    error = std::string(d.error);
  });
  const std::vector<uint8_t> junk = {0xDE, 0xAD, 0xBE, 0xEF, 1, 2, 3, 4, 5};
  dut.publishRaw(channels::kPlacement, junk);
  EXPECT_EQ(dut.drain(), 1);
  EXPECT_EQ(calls, 1);
  EXPECT_NE(error.find("SWARMBUILD_PLACEMENT: not a swarmbuild_v1.placement_report_t"),
            std::string::npos)
      << error;
}

TEST(MessageBusTest, AHandlersExceptionComesOutOfHandleNotOutOfLcm) {
  MessageBus dut("memq://");
  dut.subscribe(channels::kCensus, [](const Delivery&) { throw Error("handler failed"); });
  dut.publish(Census{});
  EXPECT_THROW(dut.handle(0), Error);
  // The bus still works afterwards.
  dut.publish(Census{});
  EXPECT_THROW(dut.drain(), Error);
}

TEST(MessageBusTest, ManyMessagesBetweenHandleCallsAreKept) {
  // LCM's default queue (30 messages) would drop most of these silently.
  MessageBus dut("memq://");
  int got = 0;
  dut.subscribe(channels::kPlacement, [&](const Delivery&) { ++got; });
  constexpr int kMessages = 2000;
  for (int i = 0; i < kMessages; ++i) dut.publish(PlacementReport{i, "r", i + 1, {}, -1});
  EXPECT_EQ(dut.drain(), kMessages);
  EXPECT_EQ(got, kMessages);
}

std::string busError(const std::string& url, int queue = MessageBus::kDefaultQueueCapacity) {
  try {
    MessageBus dut(url, queue);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(MessageBusTest, BadUrlsAndQueuesAreErrors) {
  EXPECT_NE(busError("nosuch://")
                .find("--lcm-url \"nosuch://\": not a transport swarmbuild "
                      "uses (expected memq://, or udpm://"),
            std::string::npos)
      << busError("nosuch://");
  EXPECT_NE(busError("file:///tmp/x.lcm").find("not a transport swarmbuild uses"),
            std::string::npos);
  EXPECT_NE(busError("memq").find("not a transport"), std::string::npos);
  EXPECT_EQ(busError("memq://", 0), "--queue 0: expected at least 1 message");
}

}  // namespace
}  // namespace swarmbuild
