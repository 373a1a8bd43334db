// `run --shard i/n` and `merge`: shards of a campaign, merged, equal one run.
#include <gtest/gtest.h>

#include "catalog/catalog_sql.hpp"
#include "catalog/merge.hpp"
#include "scheduler/shard.hpp"
#include "tests/farm_fixtures.hpp"

namespace jamfarm {
namespace {

using namespace jamfarm::testing;

TEST(Shard, ParsesOnlyValidShares) {
  const Shard s = parse_shard("1/3");
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 3);
  for (const char* bad : {"3/3", "-1/2", "1", "/2", "1/", "a/2", "1/0", "1/2x"}) {
    try {
      parse_shard(bad);
      FAIL() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--shard"), std::string::npos) << e.what();
    }
  }
  // Every task is in exactly one shard.
  for (const char* h : {"a", "b", "c", "0123456789abcdef"}) {
    int n = 0;
    for (int i = 0; i < 3; ++i) n += Shard{i, 3}.holds(h);
    EXPECT_EQ(n, 1);
  }
}

TEST(Shard, ShardsMergedEqualOneRunAndMergingAgainChangesNothing) {
  const std::string whole = temp_db("whole"), a = temp_db("shard0"), b = temp_db("shard1"), merged = temp_db("merged");
  run_farm(tiny_spec(), whole, 2);
  const FarmReport ra = run_farm(tiny_spec(), a, 1, {0, 2});
  const FarmReport rb = run_farm(tiny_spec(), b, 1, {1, 2});
  EXPECT_EQ(ra.new_tasks + rb.new_tasks, 8);
  EXPECT_GT(ra.new_tasks, 0);  // the 8 tiny tasks fall in both shards
  EXPECT_GT(rb.new_tasks, 0);
  {
    Catalog m(merged, Catalog::Access::read_write);
    for (const auto& src : {a, b}) {
      const MergeReport r = merge_catalog(m, src);
      EXPECT_TRUE(r.conflicts.empty());
    }
    for (const auto& src : {a, b}) {  // again: nothing new, nothing in conflict
      const MergeReport r = merge_catalog(m, src);
      EXPECT_EQ(r.added, 0);
      EXPECT_EQ(r.completed, 0);
      EXPECT_TRUE(r.conflicts.empty());
    }
  }
  EXPECT_EQ(outcome_table(merged), outcome_table(whole));
  EXPECT_EQ(integrity(merged), "ok");
  // The merged catalog is the whole campaign: running the spec into it adds nothing.
  const FarmReport again = run_farm(tiny_spec(), merged, 1);
  EXPECT_EQ(again.new_tasks, 0);
  EXPECT_EQ(again.total, 0);
}

TEST(Shard, AShardDatabaseRefusesAnotherShardAndKeepsItsData) {
  const std::string a = temp_db("shard_only");
  run_farm(tiny_spec(), a, 1, {0, 2});
  const auto before = outcome_table(a);
  for (Shard other : {Shard{1, 2}, Shard{}}) {
    try {
      run_farm(tiny_spec(), a, 1, other);
      FAIL();
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("holds shard 0/2"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(outcome_table(a), before);
  Catalog target(a, Catalog::Access::read_write);
  EXPECT_THROW(merge_catalog(target, a), std::runtime_error);  // a shard is no merge target
}

TEST(Merge, DifferingOutcomesAreFlaggedAndTheTargetsAreKept) {
  const std::string a = temp_db("conflict_a"), b = temp_db("conflict_b"), merged = temp_db("conflict_m");
  run_farm(tiny_spec(), a, 2);
  run_farm(tiny_spec(), b, 2);
  {
    Catalog c(b, Catalog::Access::read_write);
    CatalogSql::db(c).exec("UPDATE outcomes SET json = json_set(json, '$.v_s', 1.0) WHERE task_id = 1");
  }
  Catalog m(merged, Catalog::Access::read_write);
  EXPECT_TRUE(merge_catalog(m, a).conflicts.empty());
  const MergeReport r = merge_catalog(m, b);
  ASSERT_EQ(r.conflicts.size(), 1u);
  EXPECT_NE(r.conflicts[0].find("outcomes differ"), std::string::npos) << r.conflicts[0];
  EXPECT_EQ(outcome_table(merged), outcome_table(a));
}

TEST(Merge, AnotherCampaignOrNotACatalogIsAClearError) {
  const std::string a = temp_db("m_tiny"), other = temp_db("m_other"), merged = temp_db("m_target");
  run_farm(tiny_spec(), a, 2);
  json o = tiny_spec();
  o["name"] = "other";
  o["axes"]["phi"] = {0.58};
  o["axes"]["seeds"] = 1;
  run_farm(o, other, 2);
  Catalog m(merged, Catalog::Access::read_write);
  merge_catalog(m, a);
  try {
    merge_catalog(m, other);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("only catalogs of one campaign merge"), std::string::npos) << e.what();
  }
  EXPECT_THROW(merge_catalog(m, temp_db("does_not_exist")), std::exception);
  EXPECT_EQ(outcome_table(merged), outcome_table(a));
  // Checked before anything is written: a new target is not even created.
  const std::string fresh = temp_db("m_fresh");
  try {
    check_mergeable(fresh, {a, other});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nothing was merged"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_NO_THROW(check_mergeable(fresh, {a, a}));
}

}  // namespace
}  // namespace jamfarm
