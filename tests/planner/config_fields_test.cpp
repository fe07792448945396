// The field lists of configurations: the checks accept exactly what they say, the validator
// names the flag, and a config's list visits each field once, in order.
#include "planner/config_fields.hpp"
#include "planner/sampling_planner.hpp"
#include "tests/support/validation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

namespace swarmbuild {
namespace {

struct ToyConfig {
  int count = 3;
  double delay = 0.5;
  double loss = 0;
  bool fast = true;
  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    v.field("count", self.count, "How many", checks::between(1, 10, "1 to 10"));
    v.field("delay", self.delay, "Seconds", checks::kSecondsAtLeastZero);
    v.field("loss", self.loss, "Probability", checks::kProbability);
    v.field("fast", self.fast, "Go fast");
  }
};

TEST(FieldCheckTest, AcceptsExactlyWhatItSays) {
  const FieldCheck& positive = checks::kPositiveSeconds;
  EXPECT_TRUE(positive.accepts(0.001));
  EXPECT_TRUE(positive.accepts(1e9));
  EXPECT_FALSE(positive.accepts(0));
  EXPECT_FALSE(positive.accepts(-1));
  EXPECT_FALSE(positive.accepts(NAN));
  EXPECT_FALSE(positive.accepts(INFINITY));
  EXPECT_TRUE(checks::kSecondsAtLeastZero.accepts(0));
  EXPECT_FALSE(checks::kSecondsAtLeastZero.accepts(-0.001));
  EXPECT_TRUE(checks::kProbability.accepts(0));
  EXPECT_TRUE(checks::kProbability.accepts(0.999));
  EXPECT_FALSE(checks::kProbability.accepts(1));
  EXPECT_FALSE(checks::kAnySeconds.accepts(NAN));
  EXPECT_TRUE(checks::kAnySeconds.accepts(-5));
  const FieldCheck radius{2, checks::kInf, false, true, -1, "2 or more, or -1"};
  EXPECT_TRUE(radius.accepts(-1));
  EXPECT_TRUE(radius.accepts(2));
  EXPECT_FALSE(radius.accepts(1));
  EXPECT_FALSE(radius.accepts(-2));
  EXPECT_TRUE(checks::between(1, 10, "").accepts(10));
  EXPECT_FALSE(checks::between(1, 10, "").accepts(11));
}

TEST(FieldCheckTest, TheValidatorNamesTheFlagTheValueAndWhatIsExpected) {
  EXPECT_EQ(support::validationError(ToyConfig{}), "no error");
  EXPECT_EQ(support::refusal<ToyConfig>("count", 0), "--count 0: expected 1 to 10");
  EXPECT_EQ(support::refusal<ToyConfig>("delay", -2.5), "--delay -2.5: expected seconds >= 0");
  EXPECT_EQ(support::refusal<ToyConfig>("loss", 1), "--loss 1: expected a probability in [0, 1)");
}

TEST(FieldCheckTest, TheListNamesEachFieldOnceInOrder) {
  EXPECT_EQ(fieldNames<ToyConfig>(), (std::vector<std::string>{"count", "delay", "loss", "fast"}));
  const std::vector<std::string> planner = fieldNames<PlannerConfig>();
  EXPECT_EQ(planner,
            (std::vector<std::string>{"samples", "sites", "heuristic", "site-safety", "threads"}));
}

TEST(FieldCheckTest, PlannerConfigChoicesRefuseUnknownNames) {
  PlannerConfig c;
  EXPECT_NO_THROW(c.validate());
  c.threads = PlannerConfig::kMaxThreads + 1;
  EXPECT_THROW(c.validate(), Error);
  try {
    c.validate();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "--threads 257: expected 0 (one per core) to 256");
  }
}

}  // namespace
}  // namespace swarmbuild
