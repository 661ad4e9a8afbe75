// common/status/field_violation: the violations ride on the status through copies and
// RETURN_IF_ERROR-style returns, prefixes reach every path, and a status without them reads as
// none.
#include "common/status/field_violation.h"

#include <gtest/gtest.h>

namespace clearflow::status {
namespace {

absl::Status Inner() { return InvalidField("step_size", "must be > 0, got -1"); }
absl::Status Outer() {
  if (absl::Status s = Inner(); !s.ok()) return s;  // what RETURN_IF_ERROR does
  return absl::OkStatus();
}

TEST(FieldViolationTest, InvalidFieldCarriesThePathAndReadsAsOneMessage) {
  const absl::Status s = Outer();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "step_size must be > 0, got -1");
  EXPECT_EQ(FieldViolationsOf(s),
            (std::vector<FieldViolation>{{"step_size", "must be > 0, got -1"}}));
  EXPECT_TRUE(QuotaViolationsOf(s).empty());
  const absl::Status own = InvalidField("seeds[3].x", "must be finite", "seeds[3] is not finite");
  EXPECT_EQ(own.message(), "seeds[3] is not finite");
  EXPECT_EQ(FieldViolationsOf(own)[0].field, "seeds[3].x");
}

TEST(FieldViolationTest, QuotaExceededNamesTheLimit) {
  const absl::Status s = QuotaExceeded("--max-queued", "the server is busy");
  EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(QuotaViolationsOf(s),
            (std::vector<QuotaViolation>{{"--max-queued", "the server is busy"}}));
  EXPECT_TRUE(FieldViolationsOf(s).empty());
}

TEST(FieldViolationTest, PlainStatusesHaveNone) {
  EXPECT_TRUE(FieldViolationsOf(absl::InvalidArgumentError("x")).empty());
  EXPECT_TRUE(FieldViolationsOf(absl::OkStatus()).empty());
  absl::Status ok;
  AddFieldViolation(ok, {"a", "b"});
  EXPECT_TRUE(ok.ok()) << "an OK status stays OK";
  EXPECT_TRUE(FieldViolationsOf(ok).empty());
}

TEST(FieldViolationTest, SeveralViolationsKeepTheirOrderAndText) {
  absl::Status s = InvalidField("items[0].opacity", "must be in (0, 1], got 2");
  AddFieldViolation(s, {"items[1].line_width", "must be >= 0, got -1: a colon, a 'quote'"});
  EXPECT_EQ(FieldViolationsOf(s),
            (std::vector<FieldViolation>{
                {"items[0].opacity", "must be in (0, 1], got 2"},
                {"items[1].line_width", "must be >= 0, got -1: a colon, a 'quote'"}}));
}

TEST(FieldViolationTest, WithFieldPrefixReachesTheMessageAndEveryPath) {
  const absl::Status s = WithFieldPrefix(Inner(), "params.");
  EXPECT_EQ(s.message(), "params.step_size must be > 0, got -1");
  EXPECT_EQ(FieldViolationsOf(s)[0].field, "params.step_size");
  // Without a violation of its own the prefix becomes one, so the client learns the part.
  const absl::Status plain = WithFieldPrefix(absl::InvalidArgumentError("bad"), "params.");
  ASSERT_EQ(FieldViolationsOf(plain).size(), 1u);
  EXPECT_EQ(FieldViolationsOf(plain)[0].field, "params");
  // Other codes keep their payloads and gain none.
  const absl::Status quota = WithFieldPrefix(QuotaExceeded("seeds", "too many"), "x.");
  EXPECT_EQ(QuotaViolationsOf(quota)[0].subject, "seeds");
  EXPECT_TRUE(FieldViolationsOf(quota).empty());
}

TEST(FieldViolationTest, NameFieldNamesOnlyAnInvalidArgumentWithoutAField) {
  const absl::Status named = NameField(absl::InvalidArgumentError("escapes the root"), "dataset");
  EXPECT_EQ(FieldViolationsOf(named),
            (std::vector<FieldViolation>{{"dataset", "escapes the root"}}));
  EXPECT_EQ(FieldViolationsOf(NameField(Inner(), "dataset"))[0].field, "step_size")
      << "a field named already stays";
  EXPECT_TRUE(FieldViolationsOf(NameField(absl::NotFoundError("x"), "dataset")).empty());
  const absl::StatusOr<int> value = NameField(absl::StatusOr<int>(7), "dataset");
  EXPECT_EQ(*value, 7);
}

TEST(FieldViolationTest, PrefixFieldPathsLeavesTheMessage) {
  const absl::Status s = PrefixFieldPaths(Inner(), "live[0].streamlines.params.");
  EXPECT_EQ(s.message(), "step_size must be > 0, got -1");
  EXPECT_EQ(FieldViolationsOf(s)[0].field, "live[0].streamlines.params.step_size");
}

}  // namespace
}  // namespace clearflow::status
