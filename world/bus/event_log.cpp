#include "world/bus/event_log.hpp"

#include "maps/error.hpp"
#include "world/bus/big_endian.hpp"
#include "world/bus/message_codec.hpp"

#include <fmt/format.h>
#include <lcm/lcm-cpp.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace swarmbuild {
namespace {

// The LCM event-log format (lcm/eventlog.h), big-endian: sync word, event number, timestamp,
// channel length, data length, channel, data.
constexpr uint32_t kSyncWord = 0xEDA1DA01;
constexpr std::size_t kHeaderBytes = 4 + 8 + 8 + 4 + 4;
constexpr int64_t kMaxChannelBytes = 999;  // what LCM's own reader accepts

}  // namespace

struct EventLogWriter::Impl {
  explicit Impl(const std::string& path) : log(path, "w") {}
  lcm::LogFile log;
};

EventLogWriter::EventLogWriter(const std::string& path) : path_(path) {
  errno = 0;
  impl_ = std::make_unique<Impl>(path);
  if (!impl_->log.good()) {
    throw Error(fmt::format("{}: cannot create the event log ({})", path,
                            errno != 0 ? std::strerror(errno) : "unknown reason"));
  }
}

EventLogWriter::~EventLogWriter() = default;

void EventLogWriter::write(SimTime timestamp, std::string_view channel,
                           std::span<const uint8_t> data) {
  lcm::LogEvent event;
  event.eventnum = events_;  // LCM numbers the events itself, in the same way
  event.timestamp = timestamp;
  event.channel = std::string(channel);
  event.datalen = static_cast<int32_t>(data.size());
  event.data = const_cast<uint8_t*>(data.data());  // LCM's struct is not const-correct
  if (impl_->log.writeEvent(&event) != 0) {
    throw Error(fmt::format("{}: cannot write event {} ({})", path_, events_,
                            errno != 0 ? std::strerror(errno) : "unknown reason"));
  }
  ++events_;
}

void EventLogWriter::write(SimTime timestamp, const Message& message) {
  const std::vector<uint8_t> bytes = encodeMessage(message);
  write(timestamp, channelOf(message), bytes);
}

void EventLogWriter::flush() {
  if (std::fflush(impl_->log.getFilePtr()) != 0) {
    throw Error(fmt::format("{}: cannot write the event log ({})", path_, std::strerror(errno)));
  }
}

EventLogContents readEventLog(const std::string& path, TruncatedTail tail) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw Error(fmt::format(
        "{}: {}", path, std::filesystem::exists(path, ec) ? "not a file" : "no such event log"));
  }
  std::ifstream in(path, std::ios::binary);
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(fmt::format("{}: cannot read the file", path));

  EventLogContents contents;
  std::size_t offset = 0;
  int64_t index = 0;
  const auto truncated = [&](std::size_t need) {
    if (tail == TruncatedTail::kDrop) {
      contents.droppedTailBytes = bytes.size() - offset;
      return;
    }
    throw Error(
        fmt::format("{}: byte {}: event {}: truncated: the event needs {} bytes, {} are "
                    "left (was the writer stopped while writing?)",
                    path, offset, index, need, bytes.size() - offset));
  };
  while (offset < bytes.size()) {
    const std::size_t left = bytes.size() - offset;
    // The sync word is checked first, even in a short tail: garbage is damage, not truncation.
    uint32_t sync = 0, expect = 0;
    const std::size_t syncBytes = std::min<std::size_t>(4, left);
    for (std::size_t i = 0; i < syncBytes; ++i) {
      sync = (sync << 8) | bytes[offset + i];
      expect = (expect << 8) | ((kSyncWord >> (8 * (3 - i))) & 0xFF);
    }
    if (sync != expect) {
      throw Error(
          fmt::format("{}: byte {}: event {}: expected the LCM sync word 0xEDA1DA01, "
                      "found 0x{:0{}X} (not an LCM event log, or a damaged one)",
                      path, offset, index, sync, 2 * syncBytes));
    }
    if (left < kHeaderBytes) {
      truncated(kHeaderBytes);
      break;
    }
    LoggedEvent event;
    event.offset = offset;
    event.eventNumber = static_cast<int64_t>(readBigEndian(bytes, offset + 4, 8));
    event.timestamp = static_cast<SimTime>(readBigEndian(bytes, offset + 12, 8));
    const auto channelBytes = static_cast<int32_t>(readBigEndian(bytes, offset + 20, 4));
    const auto dataBytes = static_cast<int32_t>(readBigEndian(bytes, offset + 24, 4));
    if (channelBytes < 1 || channelBytes > kMaxChannelBytes) {
      throw Error(fmt::format("{}: byte {}: event {}: channel length {}, expected 1 to {}", path,
                              offset, index, channelBytes, kMaxChannelBytes));
    }
    if (dataBytes < 0) {
      throw Error(fmt::format("{}: byte {}: event {}: data length {}, expected at least 0", path,
                              offset, index, dataBytes));
    }
    const std::size_t need =
        kHeaderBytes + static_cast<std::size_t>(channelBytes) + static_cast<std::size_t>(dataBytes);
    if (left < need) {
      truncated(need);
      break;
    }
    const auto* channel = reinterpret_cast<const char*>(bytes.data() + offset + kHeaderBytes);
    event.channel.assign(channel, static_cast<std::size_t>(channelBytes));
    const auto dataBegin =
        bytes.begin() + static_cast<std::ptrdiff_t>(offset + kHeaderBytes) + channelBytes;
    event.data.assign(dataBegin, dataBegin + dataBytes);
    contents.events.push_back(std::move(event));
    offset += need;
    ++index;
  }
  return contents;
}

}  // namespace swarmbuild
