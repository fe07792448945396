#pragma once

#include "world/bus/messages.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace swarmbuild {

/// One message as it arrived: its channel, its bytes (for event logs) and either the decoded
/// message or, when the bytes could not be decoded, the reason. Valid during the call only.
struct Delivery {
  std::string_view channel;
  std::span<const uint8_t> bytes;
  const Message* message = nullptr;  ///< Null when decoding failed.
  std::string_view error;            ///< Why decoding failed (empty when message is set).
};

/// The message bus: LCM behind one small interface (STYLE.md). Publishes our message types
/// and delivers them decoded, on channels of channels::. Transports, by URL:
/// - `memq://`: in-process, for simulations and tests. It drops messages published on a
///   channel with no subscriber: subscribe first.
/// - `udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304`: multicast between processes.
///   Needs a multicast route (`ip route add 224.0.0.0/4 dev lo`); set recv_buf_size so that
///   bursts are not dropped by the kernel.
/// - "": LCM's default (the LCM_DEFAULT_URL environment variable, else udpm).
/// Every subscription queues up to `queueCapacity` messages between handle() calls (LCM's
/// default of 30 silently drops under load). Not thread safe: one thread publishes and handles.
class MessageBus {
 public:
  /// Messages each subscription holds before LCM drops the oldest.
  static constexpr int kDefaultQueueCapacity = 100000;

  /// Connects. Throws Error naming the URL when LCM cannot start the transport (for udpm, the
  /// usual cause is a missing multicast route).
  explicit MessageBus(const std::string& url, int queueCapacity = kDefaultQueueCapacity);
  ~MessageBus();
  MessageBus(const MessageBus&) = delete;
  MessageBus& operator=(const MessageBus&) = delete;

  const std::string& url() const;

  /// Encodes and publishes on the message's channel. Throws Error if LCM refuses.
  void publish(const Message& message);
  /// Publishes raw bytes (tests of bad input, relays). Throws Error if LCM refuses.
  void publishRaw(std::string_view channel, std::span<const uint8_t> bytes);

  using Handler = std::function<void(const Delivery&)>;
  /// Delivers every message on `channel` (exact name) to `handler`, decoded; bytes that do not
  /// decode are delivered with the reason, never thrown. Handlers run inside handle().
  void subscribe(std::string_view channel, Handler handler);

  /// Waits up to `timeoutMs` milliseconds (0: not at all) for one message and delivers it.
  /// Returns true if a message was delivered, false on timeout or on a signal. An exception
  /// thrown by a handler is caught inside LCM's callback and rethrown here.
  bool handle(int timeoutMs);
  /// Delivers everything already queued; returns how many.
  int drain();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarmbuild
