#pragma once

#include "world/bus/messages.hpp"

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace swarmbuild {

/// The bytes of a message on the wire: the LCM encoding of its swarmbuild_v1 type (with the
/// type's fingerprint first), ready for a bus or an event log. Deterministic.
std::vector<uint8_t> encodeMessage(const Message& message);

/// Decodes the bytes received on `channel`. Throws Error naming the channel and what is wrong
/// (an unknown channel, too few bytes, another type or another version of the types, an array
/// longer than the message, bytes left over, a value outside its range). Never crashes and
/// never allocates more than a small multiple of `bytes.size()`, whatever the bytes.
Message decodeMessage(std::string_view channel, std::span<const uint8_t> bytes);

/// True for the channels of channels:: (those decodeMessage knows).
bool isSwarmbuildChannel(std::string_view channel);

/// Every channel decodeMessage knows, in the order of its table.
std::vector<std::string_view> swarmbuildChannels();

/// The full LCM type name carried on a channel ("swarmbuild_v1.placement_report_t"), or "" for
/// a channel that is not ours.
std::string_view lcmTypeOf(std::string_view channel);

}  // namespace swarmbuild
