// The one place that knows the generated LCM types: conversion between world/bus/messages.hpp and
// the swarmbuild_v1 wire types, with a decoder that survives any bytes (the bytes are checked
// against the wire shapes generated from lcmtypes/*.lcm before lcm-gen's decoder reads them).
#include "world/bus/message_codec.hpp"

#include "maps/error.hpp"
#include "world/bus/big_endian.hpp"
#include "world/bus/wire_shape.hpp"

#include <fmt/format.h>

#include <swarmbuild_v1/census_t.hpp>
#include <swarmbuild_v1/fault_event_t.hpp>
#include <swarmbuild_v1/placement_ack_t.hpp>
#include <swarmbuild_v1/placement_report_t.hpp>
#include <swarmbuild_v1/planner_status_t.hpp>
#include <swarmbuild_v1/rate_update_t.hpp>
#include <swarmbuild_v1/robot_route_t.hpp>
#include <swarmbuild_v1/robot_state_t.hpp>
#include <swarmbuild_v1/site_set_t.hpp>
#include <swarmbuild_v1/target_change_t.hpp>
#include <swarmbuild_v1/wire_shapes.hpp>
#include <swarmbuild_v1/world_t.hpp>

#include <array>
#include <climits>
#include <exception>
#include <string>
#include <type_traits>

namespace swarmbuild {
namespace {

namespace wire = swarmbuild_v1;

static_assert(wire::kLcmPackage == kMessagePackage, "lcmtypes/*.lcm declare another package");

// ReportOutcome travels as its value: the wire constants must mirror it.
static_assert(static_cast<int8_t>(ReportOutcome::kApplied) ==
              wire::placement_ack_t::OUTCOME_APPLIED);
static_assert(static_cast<int8_t>(ReportOutcome::kConflict) ==
              wire::placement_ack_t::OUTCOME_CONFLICT);
static_assert(static_cast<int8_t>(ReportOutcome::kHeld) == wire::placement_ack_t::OUTCOME_HELD);
static_assert(static_cast<int8_t>(ReportOutcome::kDuplicate) ==
              wire::placement_ack_t::OUTCOME_DUPLICATE);
static_assert(static_cast<int8_t>(ReportOutcome::kAlreadyFull) ==
              wire::placement_ack_t::OUTCOME_ALREADY_FULL);
static_assert(static_cast<int8_t>(ReportOutcome::kNotInTarget) ==
              wire::placement_ack_t::OUTCOME_NOT_IN_TARGET);
static_assert(static_cast<int8_t>(ReportOutcome::kMalformed) ==
              wire::placement_ack_t::OUTCOME_MALFORMED);

// RobotMode and RobotRoute's enums travel as their values too.
static_assert(static_cast<int8_t>(RobotMode::kFailed) == wire::robot_state_t::MODE_FAILED);
static_assert(static_cast<int8_t>(RobotMode::kPickingUp) == wire::robot_state_t::MODE_PICKING_UP);
static_assert(static_cast<int8_t>(RobotMode::kBackingOff) == wire::robot_state_t::MODE_BACKING_OFF);
static_assert(static_cast<int8_t>(RobotMode::kWaiting) == wire::robot_state_t::MODE_WAITING);
static_assert(static_cast<int8_t>(RobotMode::kGone) == wire::robot_state_t::MODE_GONE);
static_assert(static_cast<int8_t>(RobotMode::kReplaced) == wire::robot_state_t::MODE_REPLACED);
static_assert(static_cast<int8_t>(RobotRoute::Kind::kEnd) == wire::robot_route_t::KIND_END);
static_assert(static_cast<int8_t>(RobotRoute::Reason::kStep) == wire::robot_route_t::REASON_STEP);
static_assert(static_cast<int8_t>(RobotRoute::Reason::kLeft) == wire::robot_route_t::REASON_LEFT);

int32_t checkedCount(std::size_t n, std::string_view what) {
  SWARMBUILD_DEMAND(n <= static_cast<std::size_t>(INT32_MAX),
                    fmt::format("{}: {} elements do not fit an LCM array", what, n));
  return static_cast<int32_t>(n);
}

// The full LCM type name of a generated type: "swarmbuild_v1.site_set_t". lcm-gen 1.3.1's
// getTypeName() gives the name without the package ("site_set_t").
template <class T>
std::string_view lcmTypeName() {
  static const std::string name = std::string(wire::kLcmPackage) + "." + T::getTypeName();
  return name;
}

// The member of report_counters_t that carries ReportCounters' counter `name`. The two lists
// (ReportCounters::forEachCounter and the .lcm file) are tested to hold the same names.
int64_t wire::report_counters_t::*wireCounter(std::string_view name) {
  for (const auto& [wireName, member] : wire::WireCounters<wire::report_counters_t>::kMembers) {
    if (wireName == name) return member;
  }
  SWARMBUILD_DEMAND(false, fmt::format("report counter {} is not in report_counters_t", name));
  return nullptr;
}

template <class T>
std::vector<uint8_t> encodeLcm(const T& m) {
  const int size = m.getEncodedSize();
  std::vector<uint8_t> out(static_cast<std::size_t>(size));
  const int written = m.encode(out.data(), 0, size);
  SWARMBUILD_DEMAND(written == size, fmt::format("LCM encoding of {} failed", lcmTypeName<T>()));
  return out;
}

// Decodes a T, after checking what lcm-gen's decoder would trust blindly (checkWireShape, by
// the shape generated from T's .lcm file).
template <class T>
T decodeLcm(std::string_view channel, std::span<const uint8_t> bytes) {
  const std::string_view type = lcmTypeName<T>();
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) {
    throw Error(fmt::format("{}: {} bytes: too large for an LCM message", channel, bytes.size()));
  }
  if (bytes.size() < 8) {
    throw Error(
        fmt::format("{}: {} bytes: too short for an LCM message (the 8-byte type "
                    "fingerprint comes first)",
                    channel, bytes.size()));
  }
  const uint64_t hash = readBigEndian(bytes, 0, 8);
  if (hash != static_cast<uint64_t>(T::getHash())) {
    throw Error(
        fmt::format("{}: not a {}: fingerprint {:#018x}, expected {:#018x} (another "
                    "message type, or another version of the types)",
                    channel, type, hash, static_cast<uint64_t>(T::getHash())));
  }
  checkWireShape(wire::WireShapeOf<T>::kShape, bytes, 8, channel, type);
  T m;
  int used = -1;
  try {
    used = m.decode(bytes.data(), 0, static_cast<int>(bytes.size()));
  } catch (const std::exception&) {
    used = -1;  // not expected after the shape check; never let it out
  }
  if (used < 0 || static_cast<std::size_t>(used) != bytes.size()) {
    throw Error(fmt::format("{}: malformed {} ({} bytes)", channel, type, bytes.size()));
  }
  return m;
}

template <class Enum>
Enum checkedEnum(std::string_view channel, std::string_view field, int8_t value, int8_t last) {
  if (value < 0 || value > last) {
    throw Error(fmt::format("{}: {} {}: expected 0 to {}", channel, field, value, last));
  }
  return static_cast<Enum>(value);
}

wire::cell_t toWire(Cell c) {
  wire::cell_t w;
  w.x = c.x;
  w.y = c.y;
  w.z = c.z;
  return w;
}

Cell fromWire(const wire::cell_t& w) { return {w.x, w.y, w.z}; }

std::vector<wire::cell_t> toWire(const std::vector<Cell>& cells) {
  std::vector<wire::cell_t> out;
  out.reserve(cells.size());
  for (const Cell& c : cells) out.push_back(toWire(c));
  return out;
}

std::vector<Cell> fromWire(const std::vector<wire::cell_t>& cells) {
  std::vector<Cell> out;
  out.reserve(cells.size());
  for (const wire::cell_t& c : cells) out.push_back(fromWire(c));
  return out;
}

// --- encoders ---

std::vector<uint8_t> encode(const PlacementReport& m) {
  wire::placement_report_t w;
  w.utime = m.utime;
  w.seq = m.seq;
  w.site_epoch = m.siteEpoch;
  w.cell = toWire(m.cell);
  w.reporter = m.reporter;
  return encodeLcm(w);
}

wire::time_estimate_t toWire(const TimeEstimate& e) {
  wire::time_estimate_t w;
  w.valid = e.valid ? 1 : 0;
  w.expected = e.expected;
  w.normal_low = e.normalLow;
  w.normal_high = e.normalHigh;
  w.gamma_low = e.gammaLow;
  w.gamma_high = e.gammaHigh;
  return w;
}

std::vector<uint8_t> encode(const SiteSet& m) {
  wire::site_set_t w;
  w.utime = m.utime;
  w.num_sites = checkedCount(m.sites.size(), "site set");
  w.epoch = m.epoch;
  w.seed = static_cast<int64_t>(m.seed);
  w.target_version = m.targetVersion;
  w.assembled = m.assembled;
  w.remaining = m.remaining;
  w.status =
      static_cast<int8_t>(m.status == PlanStatus::kOk         ? wire::site_set_t::STATUS_OK
                          : m.status == PlanStatus::kComplete ? wire::site_set_t::STATUS_COMPLETE
                                                              : wire::site_set_t::STATUS_STUCK);
  w.samples = m.samples;
  w.failed_samples = m.failedSamples;
  w.candidates = m.candidates;
  for (const Candidate& c : m.sites) {
    wire::site_t s;
    s.cell = toWire(c.cell);
    s.configuration = static_cast<int8_t>(c.configuration);
    s.count = c.count;
    s.mean_cost = c.count > 0 ? c.meanCost() : 0.0;
    s.total_cost = c.totalCost;
    s.total_cost_squared = c.totalCostSquared;
    w.sites.push_back(s);
  }
  w.estimate = toWire(m.estimate);
  return encodeLcm(w);
}

std::vector<uint8_t> encode(const PlannerStatus& m) {
  wire::planner_status_t w;
  w.utime = m.utime;
  w.state = static_cast<int8_t>(m.state);
  w.epoch = m.epoch;
  w.target_version = m.targetVersion;
  w.target_cubes = m.targetCubes;
  w.assembled = m.assembled;
  w.remaining = m.remaining;
  w.held = m.held;
  w.off_target = m.offTarget;
  w.samples = m.planner.samples;
  w.sites = m.planner.sites;
  w.seed = static_cast<int64_t>(m.seed);
  for (std::size_t k = 0; k < 3; ++k) w.expected[k] = m.rates.expected[k];
  w.changes_accepted = m.changesAccepted;
  w.changes_refused = m.changesRefused;
  const ReportCounters& r = m.reports;
  ReportCounters::forEachCounter(
      r, [&](std::string_view name, const int64_t& value, std::string_view) {
        w.reports.*wireCounter(name) = value;
      });
  w.node = m.node;
  w.target = m.target;
  w.heuristic = std::string(toString(m.planner.heuristic));
  w.rates = m.rates.name;
  w.detail = m.detail;
  w.site_safety = std::string(toString(m.planner.siteSafety));
  w.lease = m.lease;
  return encodeLcm(w);
}

std::vector<uint8_t> encode(const TargetChange& m) {
  wire::target_change_t w;
  w.utime = m.utime;
  w.num_cells = checkedCount(m.cells.size(), "target");
  w.kind = static_cast<int8_t>(m.kind);
  w.version = m.version;
  w.cells = toWire(m.cells);
  w.source = m.source;
  return encodeLcm(w);
}

std::vector<uint8_t> encode(const RateUpdate& m) {
  wire::rate_update_t w;
  w.utime = m.utime;
  for (std::size_t k = 0; k < 3; ++k) w.expected[k] = m.rates.expected[k];
  w.name = m.rates.name;
  return encodeLcm(w);
}

std::vector<uint8_t> encode(const Census& m) {
  wire::census_t w;
  w.utime = m.utime;
  w.num_cells = checkedCount(m.cells.size(), "census");
  w.cells = toWire(m.cells);
  w.source = m.source;
  return encodeLcm(w);
}

std::vector<uint8_t> encode(const WorldRecord& m) {
  wire::world_t w;
  w.utime = m.utime;
  switch (m.world) {
    case LatticeWorld::k3d:
      w.world = wire::world_t::WORLD_3D;
      break;
    case LatticeWorld::kPlanar:
      w.world = wire::world_t::WORLD_PLANAR;
      break;
    case LatticeWorld::k3dOpen:
      w.world = wire::world_t::WORLD_3D_OPEN;
      break;
  }
  return encodeLcm(w);
}

std::vector<uint8_t> encode(const RobotState& m) {
  wire::robot_state_t w;
  w.utime = m.utime;
  w.mode = static_cast<int8_t>(m.mode);
  w.position = toWire(m.position);
  w.carrying = m.carrying ? 1 : 0;
  w.goal = toWire(m.goal);
  w.site_epoch = m.siteEpoch;
  w.deposits = m.deposits;
  w.robot = m.robot;
  return encodeLcm(w);
}

std::vector<uint8_t> encode(const RobotRoute& m) {
  SWARMBUILD_DEMAND(
      m.cells.size() == m.enterAt.size(),
      fmt::format("route of {}: {} cells, {} times", m.robot, m.cells.size(), m.enterAt.size()));
  wire::robot_route_t w;
  w.utime = m.utime;
  w.kind = static_cast<int8_t>(m.kind);
  w.reason = static_cast<int8_t>(m.reason);
  w.carrying = m.carrying ? 1 : 0;
  w.goal = toWire(m.goal);
  w.num_cells = checkedCount(m.cells.size(), "robot_route_t.cells");
  w.cells = toWire(m.cells);
  w.enter_utime = m.enterAt;
  w.robot = m.robot;
  return encodeLcm(w);
}

std::vector<uint8_t> encode(const FaultEvent& m) {
  wire::fault_event_t w;
  w.utime = m.utime;
  w.kind = static_cast<int8_t>(m.kind);
  w.cell = toWire(m.cell);
  w.source = m.source;
  w.detail = m.detail;
  return encodeLcm(w);
}

std::vector<uint8_t> encode(const PlacementAck& m) {
  wire::placement_ack_t w;
  w.utime = m.utime;
  w.reporter = m.reporter;
  w.seq = m.seq;
  w.cell = toWire(m.cell);
  w.outcome = static_cast<int8_t>(m.outcome);
  return encodeLcm(w);
}

// --- decoders ---

PlacementReport decodePlacement(std::string_view channel, std::span<const uint8_t> bytes) {
  const auto w = decodeLcm<wire::placement_report_t>(channel, bytes);
  return {w.utime, w.reporter, w.seq, fromWire(w.cell), w.site_epoch};
}

TimeEstimate fromWire(const wire::time_estimate_t& w) {
  TimeEstimate e;
  e.valid = w.valid != 0;
  e.expected = w.expected;
  e.normalLow = w.normal_low;
  e.normalHigh = w.normal_high;
  e.gammaLow = w.gamma_low;
  e.gammaHigh = w.gamma_high;
  return e;
}

SiteSet decodeSiteSet(std::string_view channel, std::span<const uint8_t> bytes) {
  const auto w = decodeLcm<wire::site_set_t>(channel, bytes);
  SiteSet m;
  m.utime = w.utime;
  m.epoch = w.epoch;
  m.seed = static_cast<uint64_t>(w.seed);
  m.targetVersion = w.target_version;
  m.assembled = w.assembled;
  m.remaining = w.remaining;
  switch (w.status) {
    case wire::site_set_t::STATUS_OK:
      m.status = PlanStatus::kOk;
      break;
    case wire::site_set_t::STATUS_COMPLETE:
      m.status = PlanStatus::kComplete;
      break;
    case wire::site_set_t::STATUS_STUCK:
      m.status = PlanStatus::kStuck;
      break;
    default:
      throw Error(fmt::format("{}: status {}: expected 0 (ok), 1 (complete) or 2 (stuck)", channel,
                              w.status));
  }
  m.samples = w.samples;
  m.failedSamples = w.failed_samples;
  m.candidates = w.candidates;
  for (std::size_t i = 0; i < w.sites.size(); ++i) {
    const wire::site_t& s = w.sites[i];
    if (s.configuration < 1 || s.configuration > 3) {
      throw Error(fmt::format("{}: site {}: configuration {}, expected 1, 2 or 3", channel, i,
                              s.configuration));
    }
    if (s.count < 0) {
      throw Error(
          fmt::format("{}: site {}: count {}, expected at least 0 (0: a renewed outstanding site)",
                      channel, i, s.count));
    }
    Candidate c;
    c.cell = fromWire(s.cell);
    c.configuration = s.configuration;
    c.count = s.count;
    c.totalCost = s.total_cost;
    c.totalCostSquared = s.total_cost_squared;
    m.sites.push_back(c);
  }
  m.estimate = fromWire(w.estimate);
  return m;
}

PlannerStatus decodeStatus(std::string_view channel, std::span<const uint8_t> bytes) {
  const auto w = decodeLcm<wire::planner_status_t>(channel, bytes);
  PlannerStatus m;
  m.utime = w.utime;
  m.state =
      checkedEnum<NodeState>(channel, "state", w.state, wire::planner_status_t::STATE_STOPPED);
  m.epoch = w.epoch;
  m.targetVersion = w.target_version;
  m.targetCubes = w.target_cubes;
  m.assembled = w.assembled;
  m.remaining = w.remaining;
  m.held = w.held;
  m.offTarget = w.off_target;
  m.planner.samples = w.samples;
  m.planner.sites = w.sites;
  try {
    m.planner.heuristic = parseSiteHeuristic(w.heuristic);
  } catch (const Error&) {
    throw Error(fmt::format("{}: heuristic \"{}\": expected quickest, most or random", channel,
                            w.heuristic));
  }
  m.seed = static_cast<uint64_t>(w.seed);
  m.rates.name = w.rates;
  for (std::size_t k = 0; k < 3; ++k) m.rates.expected[k] = w.expected[k];
  m.changesAccepted = w.changes_accepted;
  m.changesRefused = w.changes_refused;
  ReportCounters& r = m.reports;
  ReportCounters::forEachCounter(r, [&](std::string_view name, int64_t& value, std::string_view) {
    value = w.reports.*wireCounter(name);
  });
  m.node = w.node;
  m.target = w.target;
  m.detail = w.detail;
  try {
    m.planner.siteSafety = parseSiteSafety(w.site_safety);
  } catch (const Error&) {
    throw Error(
        fmt::format("{}: site_safety \"{}\": expected joint or none", channel, w.site_safety));
  }
  if (w.lease < 0) {
    throw Error(fmt::format("{}: lease {}: expected microseconds >= 0", channel, w.lease));
  }
  m.lease = w.lease;
  return m;
}

TargetChange decodeTarget(std::string_view channel, std::span<const uint8_t> bytes) {
  const auto w = decodeLcm<wire::target_change_t>(channel, bytes);
  TargetChange m;
  m.utime = w.utime;
  m.kind = checkedEnum<TargetKind>(channel, "kind", w.kind, wire::target_change_t::KIND_IN_FORCE);
  m.version = w.version;
  m.source = w.source;
  m.cells = fromWire(w.cells);
  return m;
}

RateUpdate decodeRates(std::string_view channel, std::span<const uint8_t> bytes) {
  const auto w = decodeLcm<wire::rate_update_t>(channel, bytes);
  RateUpdate m;
  m.utime = w.utime;
  m.rates.name = w.name;
  for (std::size_t k = 0; k < 3; ++k) m.rates.expected[k] = w.expected[k];
  return m;
}

Census decodeCensus(std::string_view channel, std::span<const uint8_t> bytes) {
  const auto w = decodeLcm<wire::census_t>(channel, bytes);
  return {w.utime, w.source, fromWire(w.cells)};
}

WorldRecord decodeWorld(std::string_view channel, std::span<const uint8_t> bytes) {
  const auto w = decodeLcm<wire::world_t>(channel, bytes);
  return {w.utime,
          checkedEnum<LatticeWorld>(channel, "world", w.world, wire::world_t::WORLD_3D_OPEN)};
}

RobotState decodeRobotState(std::string_view channel, std::span<const uint8_t> bytes) {
  const auto w = decodeLcm<wire::robot_state_t>(channel, bytes);
  RobotState m;
  m.utime = w.utime;
  m.robot = w.robot;
  m.mode = checkedEnum<RobotMode>(channel, "mode", w.mode, wire::robot_state_t::MODE_REPLACED);
  m.position = fromWire(w.position);
  m.carrying = w.carrying != 0;
  m.goal = fromWire(w.goal);
  m.siteEpoch = w.site_epoch;
  m.deposits = w.deposits;
  return m;
}

RobotRoute decodeRobotRoute(std::string_view channel, std::span<const uint8_t> bytes) {
  const auto w = decodeLcm<wire::robot_route_t>(channel, bytes);
  RobotRoute m;
  m.utime = w.utime;
  m.robot = w.robot;
  m.kind = checkedEnum<RobotRoute::Kind>(channel, "kind", w.kind, wire::robot_route_t::KIND_END);
  m.reason = checkedEnum<RobotRoute::Reason>(channel, "reason", w.reason,
                                             wire::robot_route_t::REASON_LEFT);
  m.carrying = w.carrying != 0;
  m.goal = fromWire(w.goal);
  m.cells = fromWire(w.cells);
  m.enterAt = w.enter_utime;
  if (m.cells.empty() || (m.kind == RobotRoute::Kind::kEnd && m.cells.size() != 1)) {
    throw Error(fmt::format("{}: {} cells: expected {}", channel, m.cells.size(),
                            m.kind == RobotRoute::Kind::kEnd ? "1 (an end)" : "at least 1"));
  }
  return m;
}

FaultEvent decodeFault(std::string_view channel, std::span<const uint8_t> bytes) {
  const auto w = decodeLcm<wire::fault_event_t>(channel, bytes);
  FaultEvent m;
  m.utime = w.utime;
  m.kind =
      checkedEnum<FaultKind>(channel, "kind", w.kind, wire::fault_event_t::KIND_ROBOT_ABANDONED);
  m.source = w.source;
  m.cell = fromWire(w.cell);
  m.detail = w.detail;
  return m;
}

PlacementAck decodePlacementAck(std::string_view channel, std::span<const uint8_t> bytes) {
  const auto w = decodeLcm<wire::placement_ack_t>(channel, bytes);
  PlacementAck m;
  m.utime = w.utime;
  m.reporter = w.reporter;
  m.seq = w.seq;
  m.cell = fromWire(w.cell);
  m.outcome = checkedEnum<ReportOutcome>(channel, "outcome", w.outcome,
                                         wire::placement_ack_t::OUTCOME_MALFORMED);
  return m;
}

// A decoder of one type as a decoder of any Message.
template <auto decode>
Message asMessage(std::string_view channel, std::span<const uint8_t> bytes) {
  return decode(channel, bytes);
}

// Which channel carries which type; the type's name comes from its generated class.
struct ChannelType {
  std::string_view channel;
  std::string_view (*type)();
  Message (*decode)(std::string_view channel, std::span<const uint8_t> bytes);
};

constexpr std::array<ChannelType, 11> kChannelTypes = {{
    {channels::kPlacement, &lcmTypeName<wire::placement_report_t>, &asMessage<decodePlacement>},
    {channels::kSites, &lcmTypeName<wire::site_set_t>, &asMessage<decodeSiteSet>},
    {channels::kStatus, &lcmTypeName<wire::planner_status_t>, &asMessage<decodeStatus>},
    {channels::kTarget, &lcmTypeName<wire::target_change_t>, &asMessage<decodeTarget>},
    {channels::kRates, &lcmTypeName<wire::rate_update_t>, &asMessage<decodeRates>},
    {channels::kCensus, &lcmTypeName<wire::census_t>, &asMessage<decodeCensus>},
    {channels::kRobotState, &lcmTypeName<wire::robot_state_t>, &asMessage<decodeRobotState>},
    {channels::kFault, &lcmTypeName<wire::fault_event_t>, &asMessage<decodeFault>},
    {channels::kPlacementAck, &lcmTypeName<wire::placement_ack_t>, &asMessage<decodePlacementAck>},
    {channels::kWorld, &lcmTypeName<wire::world_t>, &asMessage<decodeWorld>},
    {channels::kRobotRoute, &lcmTypeName<wire::robot_route_t>, &asMessage<decodeRobotRoute>},
}};

const ChannelType* findChannel(std::string_view channel) {
  for (const ChannelType& c : kChannelTypes) {
    if (c.channel == channel) return &c;
  }
  return nullptr;
}

}  // namespace

std::string_view lcmTypeOf(std::string_view channel) {
  const ChannelType* c = findChannel(channel);
  return c != nullptr ? c->type() : std::string_view{};
}

bool isSwarmbuildChannel(std::string_view channel) { return findChannel(channel) != nullptr; }

std::vector<std::string_view> swarmbuildChannels() {
  std::vector<std::string_view> out;
  for (const ChannelType& c : kChannelTypes) out.push_back(c.channel);
  return out;
}

std::vector<uint8_t> encodeMessage(const Message& message) {
  return std::visit([](const auto& m) { return encode(m); }, message);
}

Message decodeMessage(std::string_view channel, std::span<const uint8_t> bytes) {
  if (const ChannelType* c = findChannel(channel)) return c->decode(channel, bytes);
  std::string known;
  for (const ChannelType& c : kChannelTypes)
    known += (known.empty() ? "" : ", ") + std::string(c.channel);
  throw Error(fmt::format("{}: not a swarmbuild channel (expected one of {})", channel, known));
}

}  // namespace swarmbuild
