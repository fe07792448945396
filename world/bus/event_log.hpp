#pragma once

#include "planner/sim_time.hpp"
#include "world/bus/messages.hpp"

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace swarmbuild {

/// One event of an LCM event log: what was on which channel, and when.
struct LoggedEvent {
  int64_t eventNumber = 0;  ///< 0, 1, 2, ... as written.
  SimTime timestamp = 0;    ///< Simulated microseconds in swarmbuild's logs (lcm-logger writes
                            ///< wall-clock microseconds since 1970 instead).
  std::string channel;
  std::vector<uint8_t> data;
  std::size_t offset = 0;  ///< Byte offset of the event in the file (for error texts).
};

/// Writes the standard LCM event-log format (read by lcm-logplayer, lcm-spy, lcm::LogFile),
/// stamped with simulated time (unlike LCM's file:// provider, which stamps wall-clock time).
/// The same events give the same bytes. Not thread safe.
class EventLogWriter {
 public:
  /// Creates or truncates `path`. Throws Error naming the path if it cannot be written.
  explicit EventLogWriter(const std::string& path);
  ~EventLogWriter();
  EventLogWriter(const EventLogWriter&) = delete;
  EventLogWriter& operator=(const EventLogWriter&) = delete;

  const std::string& path() const { return path_; }
  /// Events written so far.
  int64_t events() const { return events_; }

  /// Appends an event. Throws Error if the write fails (disk full, ...).
  void write(SimTime timestamp, std::string_view channel, std::span<const uint8_t> data);
  /// Appends `message`, encoded, on its channel.
  void write(SimTime timestamp, const Message& message);
  /// Pushes what is buffered to the file (so that a killed process loses at most the events
  /// since the last flush). Throws Error if it fails.
  void flush();

 private:
  struct Impl;
  std::string path_;
  std::unique_ptr<Impl> impl_;
  int64_t events_ = 0;
};

/// What to do with an incomplete last event (a writer killed in the middle of it).
enum class TruncatedTail {
  kError,  ///< Throw Error, like any other damage.
  kDrop,   ///< Drop it; everything before it is read.
};

/// What readEventLog found.
struct EventLogContents {
  std::vector<LoggedEvent> events;
  std::size_t droppedTailBytes = 0;  ///< Bytes of an incomplete last event that was dropped.
};

/// Reads a whole LCM event log, strictly: throws Error naming the file, the byte offset, the
/// event number and what was expected (the LCM sync word, a channel name of 1 to 999 bytes,
/// a data length that fits the file). Unlike lcm::LogFile, it never skips damage silently.
EventLogContents readEventLog(const std::string& path, TruncatedTail tail = TruncatedTail::kError);

}  // namespace swarmbuild
