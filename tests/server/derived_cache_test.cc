// DatasetRegistry's derived-data cache: bounded in bytes, least recently used evicted first,
// entries in use survive eviction, and an entry bigger than the budget is refused by name.
// builtin/double_gyre has 21 small steps (201 x 101 x 3 points), so entries are cheap.
#include <gtest/gtest.h>

#include "common/field/time_series.h"
#include "server/dataset/dataset_registry.h"

namespace clearflow::server {
namespace {

constexpr char kGyre[] = "builtin/double_gyre";

// Bytes one double_gyre step costs in the cache (its snapshot).
size_t StepBytes() {
  DatasetRegistry registry(DatasetRegistry::Options{});
  auto fields = registry.Derived(kGyre, 0);
  EXPECT_TRUE(fields.ok()) << fields.status();
  EXPECT_EQ(registry.CachedEntries(), 1u);
  return registry.CachedBytes();
}

DatasetRegistry::Options WithBudget(size_t bytes) {
  DatasetRegistry::Options options;
  options.derived_cache_bytes = bytes;
  return options;
}

TEST(DerivedCache, ChargesTheSnapshotBytes) {
  DatasetRegistry registry(DatasetRegistry::Options{});
  auto fields = registry.Derived(kGyre, 3);
  ASSERT_TRUE(fields.ok()) << fields.status();
  EXPECT_EQ(registry.CachedBytes(), field::SnapshotBytes(*(*fields)->snapshot()));
  EXPECT_GT(registry.CachedBytes(), 0u);
}

TEST(DerivedCache, EvictsTheLeastRecentlyUsedStepWhenTheBytesRunOut) {
  const size_t step = StepBytes();
  DatasetRegistry registry(WithBudget(step * 5 / 2));  // room for two steps, not three
  auto s0 = registry.Derived(kGyre, 0);
  auto s1 = registry.Derived(kGyre, 1);
  ASSERT_TRUE(s0.ok() && s1.ok());
  EXPECT_EQ(registry.CachedEntries(), 2u);
  EXPECT_EQ(registry.Derived(kGyre, 0)->get(), s0->get()) << "a hit returns the cached entry";
  // Step 0 was used last, so step 1 goes when step 2 arrives.
  auto s2 = registry.Derived(kGyre, 2);
  ASSERT_TRUE(s2.ok());
  EXPECT_EQ(registry.CachedEntries(), 2u);
  EXPECT_LE(registry.CachedBytes(), step * 5 / 2);
  EXPECT_EQ(registry.Derived(kGyre, 0)->get(), s0->get());
  EXPECT_EQ(registry.Derived(kGyre, 2)->get(), s2->get());
  auto s1_again = registry.Derived(kGyre, 1);
  ASSERT_TRUE(s1_again.ok());
  EXPECT_NE(s1_again->get(), s1->get()) << "step 1 was evicted and loaded afresh";
  // The evicted entry is still usable by whoever holds it.
  EXPECT_EQ((*s1)->snapshot()->grid.NumPoints(), (*s1_again)->snapshot()->grid.NumPoints());
  EXPECT_TRUE((*s1)->Get(derived::Attribute::kVelocityMagnitude).ok());
}

TEST(DerivedCache, AStepBiggerThanTheBudgetIsRefusedNamingIt) {
  const size_t step = StepBytes();
  DatasetRegistry registry(WithBudget(step / 2));
  auto fields = registry.Derived(kGyre, 0);
  EXPECT_EQ(fields.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_NE(fields.status().message().find("--cache-mb"), std::string::npos) << fields.status();
  EXPECT_EQ(registry.CachedEntries(), 0u);
  EXPECT_EQ(registry.CachedBytes(), 0u);
}

TEST(DerivedCache, ComputedAttributesAreChargedWithTheirGradient) {
  const size_t step = StepBytes();
  DatasetRegistry registry(WithBudget(size_t{1} << 30));
  auto fields = registry.Derived(kGyre, 0);
  ASSERT_TRUE(fields.ok());
  const size_t points = size_t((*fields)->snapshot()->grid.NumPoints());
  auto q = registry.Attribute(*fields, derived::Attribute::kQ);
  ASSERT_TRUE(q.ok()) << q.status();
  // q (1 float per point) plus the velocity gradient it comes from (9 floats per point).
  EXPECT_EQ(registry.CachedBytes(), step + points * (1 + 9) * sizeof(float));
  ASSERT_TRUE(registry.Attribute(*fields, derived::Attribute::kQ).ok());
  EXPECT_EQ(registry.CachedBytes(), step + points * 10 * sizeof(float)) << "charged once";
  ASSERT_TRUE(registry.Attribute(*fields, derived::Attribute::kVorticity).ok());
  EXPECT_EQ(registry.CachedBytes(), step + points * 13 * sizeof(float));
}

TEST(DerivedCache, AnAttributeThatWouldOutgrowTheBudgetIsRefusedBeforeComputing) {
  const size_t step = StepBytes();
  DatasetRegistry registry(WithBudget(step * 2));  // the gradient alone is 3 steps' worth
  auto fields = registry.Derived(kGyre, 0);
  ASSERT_TRUE(fields.ok());
  auto q = registry.Attribute(*fields, derived::Attribute::kQ);
  EXPECT_EQ(q.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_NE(q.status().message().find("--cache-mb"), std::string::npos) << q.status();
  EXPECT_EQ(registry.CachedBytes(), step);
}

TEST(DerivedCache, ChargingAnAttributeEvictsOtherSteps) {
  const size_t step = StepBytes();
  DatasetRegistry probe(DatasetRegistry::Options{});
  const size_t points = size_t((*probe.Derived(kGyre, 0))->snapshot()->grid.NumPoints());
  const size_t with_q = step + points * 10 * sizeof(float);
  DatasetRegistry registry(WithBudget(with_q + step / 2));  // step 0 with q, nothing else
  auto s0 = registry.Derived(kGyre, 0);
  auto s1 = registry.Derived(kGyre, 1);
  ASSERT_TRUE(s0.ok() && s1.ok());
  EXPECT_EQ(registry.CachedEntries(), 2u);
  ASSERT_TRUE(registry.Attribute(*s0, derived::Attribute::kQ).ok());
  EXPECT_EQ(registry.CachedEntries(), 1u);
  EXPECT_EQ(registry.CachedBytes(), with_q);
  EXPECT_EQ(registry.Derived(kGyre, 0)->get(), s0->get());
}

}  // namespace
}  // namespace clearflow::server
