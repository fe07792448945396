#include "world/bus/message_bus.hpp"

#include "maps/error.hpp"
#include "world/bus/message_codec.hpp"

#include <fmt/format.h>
#include <lcm/lcm.h>

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <exception>
#include <optional>
#include <utility>
#include <vector>

namespace swarmbuild {

// LCM's C API: lcm-cpp's member-function subscriptions hand the callback a broken object under
// GCC 12's -fsanitize=undefined (found by the sanitizer build), and the C API is all we need.
struct MessageBus::Impl {
  // One subscription: decodes, then hands over. LCM calls it from C: nothing may escape.
  struct Subscriber {
    Impl* impl = nullptr;
    std::string channel;
    Handler handler;
    lcm_subscription_t* subscription = nullptr;
  };

  static void onMessage(const lcm_recv_buf_t* buffer, const char* received, void* user) {
    auto* subscriber = static_cast<Subscriber*>(user);
    try {
      const std::span<const uint8_t> bytes(static_cast<const uint8_t*>(buffer->data),
                                           buffer->data_size);
      std::optional<Message> message;
      std::string error;
      try {
        message = decodeMessage(received, bytes);
      } catch (const Error& e) {
        error = e.what();
      }
      subscriber->handler({received, bytes, message ? &*message : nullptr, error});
    } catch (...) {
      if (!subscriber->impl->pending) subscriber->impl->pending = std::current_exception();
    }
  }

  Impl(const std::string& u, int capacity)
      : url(u), lcm(lcm_create(u.empty() ? nullptr : u.c_str())), queueCapacity(capacity) {}
  ~Impl() {
    if (lcm == nullptr) return;
    for (const auto& s : subscribers) lcm_unsubscribe(lcm, s->subscription);
    lcm_destroy(lcm);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  std::string url;
  lcm_t* lcm;
  int queueCapacity;
  std::vector<std::unique_ptr<Subscriber>> subscribers;
  std::exception_ptr pending;  // the first exception a handler threw, rethrown by handle()
};

namespace {

constexpr const char* kUrlHelp =
    "expected memq://, or udpm://GROUP:PORT?ttl=0&recv_buf_size=BYTES, which needs a multicast "
    "route, e.g. `ip route add 224.0.0.0/4 dev lo`";

// Runs `f` with stderr sent to a temporary file, and returns what was written there: LCM's C
// code reports why a transport failed on stderr, and we want it in one error line instead.
template <class F>
std::string capturingStderr(F&& f) {
  std::fflush(stderr);
  std::FILE* capture = std::tmpfile();
  const int saved = capture != nullptr ? dup(STDERR_FILENO) : -1;
  if (saved >= 0) dup2(fileno(capture), STDERR_FILENO);
  f();
  std::string text;
  if (saved >= 0) {
    std::fflush(stderr);
    dup2(saved, STDERR_FILENO);
    close(saved);
    std::rewind(capture);
    char buffer[512];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, capture)) > 0) text.append(buffer, n);
  }
  if (capture != nullptr) std::fclose(capture);
  return text;
}

}  // namespace

MessageBus::MessageBus(const std::string& url, int queueCapacity) {
  if (queueCapacity < 1) {
    throw Error(fmt::format("--queue {}: expected at least 1 message", queueCapacity));
  }
  // Only the transports we test. (file:// would stamp wall-clock time: logs are written by
  // EventLogWriter instead.)
  const std::string provider = url.substr(0, url.find("://"));
  if (!url.empty() &&
      (url.find("://") == std::string::npos || (provider != "memq" && provider != "udpm"))) {
    throw Error(
        fmt::format("--lcm-url \"{}\": not a transport swarmbuild uses ({})", url, kUrlHelp));
  }
  std::string said = capturingStderr([&] { impl_ = std::make_unique<Impl>(url, queueCapacity); });
  if (impl_->lcm == nullptr) {
    // One line: every run of blanks and newlines becomes one space.
    std::string line;
    for (char c : said) {
      const bool blank = c == '\n' || c == ' ' || c == '\t';
      if (!blank) {
        line += c;
      } else if (!line.empty() && line.back() != ' ') {
        line += ' ';
      }
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    said = line;
    throw Error(fmt::format("--lcm-url \"{}\": LCM could not start this transport{} ({})", url,
                            said.empty() ? "" : ": " + said, kUrlHelp));
  }
  if (!said.empty()) std::fputs(said.c_str(), stderr);  // warnings of a transport that works
}

MessageBus::~MessageBus() = default;

const std::string& MessageBus::url() const { return impl_->url; }

void MessageBus::publish(const Message& message) {
  const std::vector<uint8_t> bytes = encodeMessage(message);
  publishRaw(channelOf(message), bytes);
}

void MessageBus::publishRaw(std::string_view channel, std::span<const uint8_t> bytes) {
  const std::string name(channel);
  if (lcm_publish(impl_->lcm, name.c_str(), bytes.data(),
                  static_cast<unsigned int>(bytes.size())) != 0) {
    throw Error(
        fmt::format("{}: LCM could not publish {} bytes on {}", impl_->url, bytes.size(), name));
  }
}

void MessageBus::subscribe(std::string_view channel, Handler handler) {
  auto subscriber = std::make_unique<Impl::Subscriber>();
  subscriber->impl = impl_.get();
  subscriber->channel = std::string(channel);
  subscriber->handler = std::move(handler);
  // LCM reads the name as an anchored regular expression; ours have no special characters.
  subscriber->subscription =
      lcm_subscribe(impl_->lcm, subscriber->channel.c_str(), &Impl::onMessage, subscriber.get());
  SWARMBUILD_DEMAND(subscriber->subscription != nullptr, "LCM refused a subscription");
  lcm_subscription_set_queue_capacity(subscriber->subscription, impl_->queueCapacity);
  impl_->subscribers.push_back(std::move(subscriber));
}

bool MessageBus::handle(int timeoutMs) {
  errno = 0;
  const int status = lcm_handle_timeout(impl_->lcm, timeoutMs);
  if (impl_->pending) std::rethrow_exception(std::exchange(impl_->pending, nullptr));
  if (status < 0) {
    if (errno == EINTR) return false;  // a signal: the caller decides whether to stop
    throw Error(fmt::format("{}: LCM failed while receiving", impl_->url));
  }
  return status > 0;
}

int MessageBus::drain() {
  int handled = 0;
  while (handle(0)) ++handled;
  return handled;
}

}  // namespace swarmbuild
