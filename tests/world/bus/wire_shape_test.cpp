// The wire shapes generated from .lcm files (scripts/generate_wire_shapes.py) and the check that
// walks bytes by them: each shape of lcmtypes/ matches what lcm-gen encodes; nested structs of
// varying size (tests/world/bus/wire_shape_types/, which lcmtypes/ does not need yet) are walked
// field by field, and every damaged byte is refused or decodes; the generator refuses what it
// does not understand with one line naming the file and line.
#include "world/bus/wire_shape.hpp"
#include "tests/support/sample_messages.hpp"
#include "tests/support/scratch_dir.hpp"

#include "maps/error.hpp"
#include "tests/support/program.hpp"
#include "world/bus/message_codec.hpp"

#include <gtest/gtest.h>
#include <swarmbuild_v1/wire_shapes.hpp>
#include <swarmbuild_wire_test/wire_shapes.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace swarmbuild {
namespace {

namespace fs = std::filesystem;
namespace wire = swarmbuild_v1;
namespace test = swarmbuild_wire_test;

template <class T>
std::vector<uint8_t> lcmEncode(const T& m) {
  std::vector<uint8_t> out(static_cast<std::size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(out.data(), 0, static_cast<int>(out.size())), static_cast<int>(out.size()));
  return out;
}

std::string checkError(const WireStruct& shape, const std::vector<uint8_t>& bytes) {
  try {
    checkWireShape(shape, bytes, 8, "ORDER", "swarmbuild_wire_test.order_t");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// --- lcmtypes/: each generated shape against lcm-gen's own encoding ---

// Names, smallest size (every array and string empty) and fixed size of one type.
template <class T>
void expectShapeOfType() {
  const WireStruct& shape = wire::WireShapeOf<T>::kShape;
  EXPECT_EQ(shape.name, T::getTypeName());
  const T empty{};  // zeros: every length 0, every string ""
  EXPECT_EQ(shape.minBytes, empty._getEncodedSizeNoHash()) << shape.name;
  if (shape.fixedBytes >= 0) {
    EXPECT_EQ(shape.fixedBytes, shape.minBytes) << shape.name;
  }
}

TEST(WireShapeTest, EachTypeHasTheSizesOfItsGeneratedClass) {
  expectShapeOfType<wire::cell_t>();
  expectShapeOfType<wire::census_t>();
  expectShapeOfType<wire::fault_event_t>();
  expectShapeOfType<wire::placement_ack_t>();
  expectShapeOfType<wire::placement_report_t>();
  expectShapeOfType<wire::planner_status_t>();
  expectShapeOfType<wire::rate_update_t>();
  expectShapeOfType<wire::report_counters_t>();
  expectShapeOfType<wire::robot_route_t>();
  expectShapeOfType<wire::robot_state_t>();
  expectShapeOfType<wire::site_set_t>();
  expectShapeOfType<wire::site_t>();
  expectShapeOfType<wire::target_change_t>();
  expectShapeOfType<wire::time_estimate_t>();
  expectShapeOfType<wire::world_t>();
  // The nested types of fixed size are checked as bytes; those with arrays are not fixed.
  EXPECT_EQ(wire::WireShapeOf<wire::site_t>::kShape.fixedBytes, 41);
  EXPECT_EQ(wire::WireShapeOf<wire::cell_t>::kShape.fixedBytes, 12);
  EXPECT_EQ(wire::WireShapeOf<wire::site_set_t>::kShape.fixedBytes, -1);
}

// A message with non-empty arrays and strings: its shape covers its encoding exactly.
template <class T>
void expectShapeCovers(const Message& m) {
  const WireStruct& shape = wire::WireShapeOf<T>::kShape;
  const std::string_view channel = channelOf(m);
  EXPECT_EQ(lcmTypeOf(channel), std::string(wire::kLcmPackage) + "." + T::getTypeName());
  std::vector<uint8_t> bytes = encodeMessage(m);
  EXPECT_NO_THROW(checkWireShape(shape, bytes, 8, channel, lcmTypeOf(channel))) << channel;
  bytes.push_back(0);
  EXPECT_THROW(checkWireShape(shape, bytes, 8, channel, lcmTypeOf(channel)), Error) << channel;
  bytes.resize(bytes.size() - 2);
  EXPECT_THROW(checkWireShape(shape, bytes, 8, channel, lcmTypeOf(channel)), Error) << channel;
}

TEST(WireShapeTest, EachMessageTypesShapeCoversItsEncoding) {
  expectShapeCovers<wire::placement_report_t>(PlacementReport{1, "robot-7", 42, {3, -4, 5}, 11});
  expectShapeCovers<wire::site_set_t>(support::sampleSiteSet());
  expectShapeCovers<wire::planner_status_t>(support::sampleStatus());
  expectShapeCovers<wire::target_change_t>(
      TargetChange{5, TargetKind::kInForce, 3, "tower", {{0, 0, 0}, {0, 0, 1}}});
  expectShapeCovers<wire::rate_update_t>(RateUpdate{6, {"custom", {2.5, 3.5, 4.5}}});
  expectShapeCovers<wire::census_t>(Census{7, "survey", {{1, 2, 0}, {2, 2, 0}}});
  expectShapeCovers<wire::robot_state_t>(
      RobotState{8, "r1", RobotMode::kCarrying, {1, 1, 1}, true, {2, 2, 0}, 4, 9});
  expectShapeCovers<wire::fault_event_t>(
      FaultEvent{9, FaultKind::kDepositFailed, "r1", {2, 2, 0}, "site taken"});
  expectShapeCovers<wire::placement_ack_t>(
      PlacementAck{10, "module-3", 42, {3, -4, 5}, ReportOutcome::kHeld});
  expectShapeCovers<wire::world_t>(WorldRecord{11, LatticeWorld::kPlanar});
  expectShapeCovers<wire::robot_route_t>(RobotRoute{12,
                                                    "robot-1",
                                                    RobotRoute::Kind::kRoute,
                                                    RobotRoute::Reason::kToDepot,
                                                    false,
                                                    {},
                                                    {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}},
                                                    {12, 12, 14}});
}

// --- Nested structs of varying size (tests/world/bus/wire_shape_types/) ---

test::label_t label(const std::string& text, const std::vector<std::string>& tags) {
  test::label_t l{};
  l.text = text;
  l.num_tags = static_cast<int8_t>(tags.size());
  l.tags = tags;
  return l;
}

test::item_t item(int32_t id, test::label_t l, const std::vector<double>& values) {
  test::item_t it{};
  it.id = id;
  it.label = std::move(l);
  it.num_values = static_cast<int64_t>(values.size());
  it.values = values;
  it.corners[0].x = 1;
  it.corners[1].y = -1;
  it.flag = 1;
  return it;
}

test::order_t sampleOrder() {
  test::order_t o{};
  o.utime = 77;
  o.items = {item(1, label("first", {"a", "bc"}), {1.5, 2.5}), item(2, label("", {}), {}),
             item(3, label("third", {""}), {3.5})};
  o.num_items = static_cast<int16_t>(o.items.size());
  o.points.resize(2);
  o.points[1].x = 9;
  o.num_points = 2;
  o.pair[0] = label("left", {"x"});
  o.pair[1] = label("right", {});
  o.note = "note";
  return o;
}

constexpr const WireStruct& kOrder = test::WireShapeOf<test::order_t>::kShape;

TEST(WireShapeTest, NestedStructsOfVaryingSizeAreReferencedAndWalked) {
  // The generator keeps a struct of varying size as a reference, one of fixed size as bytes.
  const WireStruct& item = test::WireShapeOf<test::item_t>::kShape;
  const WireStruct& labelShape = test::WireShapeOf<test::label_t>::kShape;
  ASSERT_EQ(kOrder.fields.size(), 7u);
  EXPECT_EQ(kOrder.counts, 2);
  EXPECT_EQ(kOrder.fields[3].name, "items");
  EXPECT_EQ(kOrder.fields[3].kind, WireField::Kind::kStruct);
  EXPECT_EQ(kOrder.fields[3].shape, &item);
  EXPECT_EQ(kOrder.fields[3].lengthFrom, 0);  // num_items
  EXPECT_EQ(kOrder.fields[4].kind, WireField::Kind::kBytes);
  EXPECT_EQ(kOrder.fields[4].bytes, 4);       // point_t
  EXPECT_EQ(kOrder.fields[4].lengthFrom, 1);  // num_points
  EXPECT_EQ(kOrder.fields[5].shape, &labelShape);
  EXPECT_EQ(kOrder.fields[5].length, 2);
  EXPECT_EQ(item.fields[1].shape, &labelShape);
  EXPECT_EQ(item.fields[2].kind, WireField::Kind::kCount);
  EXPECT_EQ(item.fields[2].bytes, 8);        // an int64_t length
  EXPECT_EQ(labelShape.fields[1].bytes, 1);  // an int8_t length
  EXPECT_EQ(test::WireShapeOf<test::point_t>::kShape.fixedBytes, 4);
  EXPECT_EQ(kOrder.minBytes, test::order_t{}._getEncodedSizeNoHash());

  const std::vector<uint8_t> bytes = lcmEncode(sampleOrder());
  EXPECT_EQ(checkError(kOrder, bytes), "(no error)");
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<long>(n));
    EXPECT_NE(checkError(kOrder, cut), "(no error)") << n << " bytes";
  }
}

TEST(WireShapeTest, DamageInsideNestedStructsIsNamed) {
  const std::vector<uint8_t> bytes = lcmEncode(sampleOrder());
  const std::string size = std::to_string(bytes.size());
  // hash 8, utime 8, num_items 2, num_points 2; items[0]: id 4, label.text "first" 4 + 6 at
  // 24, label.num_tags at 34, tags "a" at 35 and "bc" at 41, num_values at 48.
  ASSERT_EQ(bytes[34], 2);
  ASSERT_EQ(bytes[38], 2);  // the low byte of "a"'s length, NUL included
  ASSERT_EQ(bytes[55], 2);  // the low byte of num_values

  std::vector<uint8_t> bad = bytes;
  bad[35] = 0x7F;  // "a"'s length: 0x7F000002
  EXPECT_NE(checkError(kOrder, bad)
                .find("ORDER: string length 2130706434 at byte 35: expected 1 "
                      "to "),
            std::string::npos)
      << checkError(kOrder, bad);
  EXPECT_NE(checkError(kOrder, bad).find("for label_t.tags"), std::string::npos);

  bad = bytes;
  bad[34] = 0xFF;  // num_tags -1
  EXPECT_EQ(checkError(kOrder, bad),
            "ORDER: array length -1 does not fit the " + size +
                " bytes of the swarmbuild_wire_test.order_t (label_t.tags at byte 35)");

  bad = bytes;
  bad[50] = 0x01;  // num_values 2^40 + 2: lcm-gen's decoder would resize to it
  EXPECT_EQ(checkError(kOrder, bad),
            "ORDER: array length 1099511627778 does not fit the " + size +
                " bytes of the swarmbuild_wire_test.order_t (item_t.values at byte 56)");

  bad = bytes;
  bad[16] = 0x7F;  // num_items 0x7F03
  EXPECT_EQ(checkError(kOrder, bad),
            "ORDER: array length 32515 does not fit the " + size +
                " bytes of the swarmbuild_wire_test.order_t (order_t.items at byte 20)");

  // Cut before the arrays (inside them, their lengths no longer fit the bytes left).
  const std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + 19);
  EXPECT_EQ(checkError(kOrder, cut),
            "ORDER: truncated swarmbuild_wire_test.order_t (19 bytes): order_t.num_points needs 2 "
            "bytes at byte 18, 1 left");
}

TEST(WireShapeTest, EveryDamagedByteIsRefusedOrDecodes) {
  // After the check, lcm-gen's decoder must read exactly the bytes (the sanitizer build watches
  // that it reads nothing outside them).
  const std::vector<uint8_t> bytes = lcmEncode(sampleOrder());
  int decoded = 0, refused = 0;
  for (std::size_t i = 8; i < bytes.size(); ++i) {  // the fingerprint is the codec's to check
    for (uint8_t value :
         {uint8_t{0x00}, uint8_t{0x01}, uint8_t{0x7F}, uint8_t{0x80}, uint8_t{0xFF}}) {
      std::vector<uint8_t> bad = bytes;
      bad[i] = value;
      if (checkError(kOrder, bad) != "(no error)") {
        ++refused;
        continue;
      }
      test::order_t o;
      EXPECT_EQ(o.decode(bad.data(), 0, static_cast<int>(bad.size())), static_cast<int>(bad.size()))
          << "byte " << i << " = " << int{value};
      ++decoded;
    }
  }
  EXPECT_GT(decoded, 0);
  EXPECT_GT(refused, 0);
}

// --- The generator on what it does not understand ---

class WireShapeGeneratorTest : public ::testing::Test {
 protected:
  swarmbuild::support::ScratchDir scratch_{"wire_shape"};
  fs::path dir_ = scratch_.path();

  // Runs the generator on one file holding `text`; its exit status and stderr.
  support::ProgramResult generate(const std::string& text) const {
    std::ofstream(lcm()) << text;
    const fs::path out = dir_ / "out.hpp", err = dir_ / "stderr.txt";
    const std::string command = std::string(SWARMBUILD_PYTHON) + " " + SWARMBUILD_SOURCE_DIR +
                                "/scripts/generate_wire_shapes.py --output " + out.string() + " " +
                                lcm() + " 2>" + err.string() + " </dev/null";
    const int status = std::system(command.c_str());
    support::ProgramResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = support::slurp(err);
    r.out = fs::exists(out) ? "wrote a header" : "";
    return r;
  }
  std::string lcm() const { return (dir_ / "bad_t.lcm").string(); }
};

TEST_F(WireShapeGeneratorTest, UnderstoodFilesGiveAHeader) {
  const support::ProgramResult r =
      generate("package p;\nstruct bad_t {\n  int32_t n, m;\n  string s[n];\n}\n");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "wrote a header");
}

TEST_F(WireShapeGeneratorTest, AnythingElseIsOneErrorNamingFileAndLine) {
  const struct {
    const char* text;
    const char* error;
  } cases[] = {
      {"package p;\nstruct bad_t {\n  int32_t n;\n  int8_t grid[n][3];\n}\n",
       ":4: error: grid: multi-dimensional arrays are not supported (use an array of a struct)"},
      {"package p;\nstruct bad_t {\n  fancy_t f;\n}\n",
       ":3: error: f: unknown type p.fancy_t (not a primitive, nor a struct of the .lcm files "
       "given)"},
      {"package p;\nstruct bad_t {\n  int32_t n;\n  bad_t children[n];\n}\n",
       ":4: error: children: recursive types are not supported (p.bad_t -> p.bad_t)"},
      {"package p;\nstruct bad_t {\n  int8_t v[n];\n  int32_t n;\n}\n",
       ":3: error: v[n]: the length must be an integer field declared earlier in the struct"},
      {"package p;\nstruct bad_t {\n  double n;\n  int8_t v[n];\n}\n",
       ":4: error: v[n]: n is not a scalar int8_t, int16_t, int32_t or int64_t"},
      {"package p;\nstruct bad_t {\n  int8_t v[0];\n}\n",
       ":3: error: array size 0: expected an integer from 1 to 2147483647"},
      {"package p;\nenum e_t { A, B };\n",
       ":2: error: enums are not supported: use an int8_t field and constants"},
      {"package p;\nstruct bad_t {\n  int32_t a\n  int32_t b;\n}\n",
       ":3: error: expected ';' after field a, found 'int32_t'"},
      {"package p;\nstruct bad_t {\n  int32_t a; @\n}\n", ":3: error: unexpected character '@'"},
      {"struct bad_t {\n  int32_t a;\n}\n",
       ":1: error: expected `package NAME;` first, found 'struct'"},
      {"package p;\nstruct empty_t {\n}\nstruct bad_t {\n  int32_t n;\n  empty_t e[n];\n}\n",
       ":6: error: e: a variable array of empty_t, which encodes to no bytes: its length could "
       "not be checked"},
      {"package p;\nstruct bad_t {\n  int32_t a;\n  int64_t a;\n}\n",
       ":4: error: a is declared twice (first on line 3)"},
      {"package p;\n/* never closed\nstruct bad_t {\n}\n",
       ":2: error: comment opened with /* is never closed"},
  };
  for (const auto& c : cases) {
    const support::ProgramResult r = generate(c.text);
    EXPECT_EQ(r.code, 1) << c.text;
    EXPECT_EQ(r.err, lcm() + c.error + "\n") << c.text;
    EXPECT_EQ(r.out, "") << "no header for\n" << c.text;
  }
}

}  // namespace
}  // namespace swarmbuild
