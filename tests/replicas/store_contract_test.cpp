// The store's contract, run against both databases it supports: SQLite (a file) and
// PostgreSQL (a throwaway cluster). Two Store objects on one database stand for two replicas.
#include "campaign_store.hpp"
#include "command_store.hpp"
#include "database.hpp"
#include "replan_store.hpp"
#include "schema.hpp"
#include "telemetry_store.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/server/store.hpp"

#include "../support/postgres_cluster.hpp"
#include "../support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <thread>

namespace waverley::server {
namespace {

class StoreContract : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() == "postgresql") {
      WAVERLEY_FRESH_POSTGRES(uri);
      url_ = uri;
    } else {
      url_ = "sqlite:" +
             (dir_.path().parent_path() / (dir_.path().filename().string() + ".db")).string();
    }
  }
  void TearDown() override {
    if (GetParam() == "sqlite") {
      for (const char* suffix : {"", "-wal", "-shm"})
        std::filesystem::remove(url_.substr(7) + suffix);
    }
  }
  const std::string& url() const { return url_; }

  static MissionRecord mission(const std::string& id, std::int64_t created = 100) {
    return {id, R"({"name": "lake )" + id + R"("})", "queued", "", created};
  }

 private:
  ::waverley::testing::TempDir dir_;
  std::string url_;
};

TEST_P(StoreContract, MissionsRoundTripAndListNewestFirstWithTheirNames) {
  Store store(url());
  store.insert_mission(mission("a", 100));
  store.insert_mission(mission("b", 200));
  store.insert_mission(mission("c", 200));
  const auto a = store.mission("a");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->status, "queued");
  EXPECT_EQ(a->body, mission("a").body);
  EXPECT_FALSE(store.mission("nope"));
  const auto recent = store.recent_missions(2);
  ASSERT_EQ(recent.size(), 2u);
  EXPECT_EQ(recent[0].id, "c");  // same second: the later insert first
  EXPECT_EQ(recent[0].body, "lake c");
  EXPECT_EQ(recent[1].id, "b");
}

// Version 1 of mission `id`: its planning claimed and finished by `replica`.
void plan_once(Store& store, const std::string& id, const std::string& replica = "r1") {
  ASSERT_EQ(store.claim_job(JobKind::kMission, replica, 60), id);
  const std::string plan = R"({"v": 1})";
  ASSERT_EQ(store.finish_planning(id, replica, &plan, "ready", ""), 1);
}

TEST_P(StoreContract, PlanVersionsCountUpPerMissionAndEachIsKept) {
  Store store(url());
  store.insert_mission(mission("a", 100));
  store.insert_mission(mission("b", 200));
  plan_once(store, "a");
  plan_once(store, "b");
  ReplanStore replans(store.database());
  const auto build = [](int v) {
    return std::make_pair("{\"v\": " + std::to_string(v) + "}", std::string("{}"));
  };
  ASSERT_TRUE(replans.commit("a", "asv-1", "x", "{}", 1, build));
  EXPECT_EQ(store.latest_plan("a")->version, 2);
  EXPECT_EQ(store.plan("a", 1)->json, R"({"v": 1})");
  EXPECT_EQ(store.plan("a", 2)->json, R"({"v": 2})");
  EXPECT_FALSE(store.plan("a", 3));
  EXPECT_EQ(store.latest_plan("b")->version, 1);
}

TEST_P(StoreContract, ReplicasReplanningOneMissionAtOnceNeverShareAVersion) {
  Store first(url());
  Store second(url());
  first.insert_mission(mission("a"));
  plan_once(first, "a");
  // Each replans its own vehicle 15 times, preparing on the latest version it sees and
  // preparing again whenever the other committed first (as the replan route does).
  const auto replan_all = [](Store& store, const std::string& vehicle, std::vector<int>& out) {
    ReplanStore replans(store.database());
    for (int i = 0; i < 15; ++i) {
      const std::string request_id = vehicle + "-" + std::to_string(i);
      for (;;) {
        const int base = store.latest_plan("a")->version;
        const auto committed = replans.commit("a", vehicle, request_id, "{}", base, [](int v) {
          return std::make_pair(std::string("{}"), "{\"v\": " + std::to_string(v) + "}");
        });
        if (committed) {
          out.push_back(committed->plan_version);
          break;
        }
      }
    }
  };
  std::vector<int> a, b;
  std::thread t([&] { replan_all(first, "asv-1", a); });
  replan_all(second, "asv-2", b);
  t.join();
  std::set<int> all(a.begin(), a.end());
  all.insert(b.begin(), b.end());
  EXPECT_EQ(all.size(), 30u);
  EXPECT_EQ(*all.begin(), 2);
  EXPECT_EQ(*all.rbegin(), 31);
  EXPECT_EQ(first.latest_plan("a")->version, 31);
}

TEST_P(StoreContract, JobsAreClaimedOldestFirstOnceAndTakenOverWhenTheLeaseRunsOut) {
  Store first(url());
  Store second(url());
  first.insert_mission(mission("old", 100));
  first.insert_mission(mission("new", 200));
  EXPECT_EQ(first.queued_jobs(JobKind::kMission), 2u);
  EXPECT_EQ(first.claim_job(JobKind::kMission, "r1", 60), "old");
  EXPECT_EQ(second.claim_job(JobKind::kMission, "r2", 3), "new");
  EXPECT_FALSE(first.claim_job(JobKind::kMission, "r1", 60));
  EXPECT_EQ(first.queued_jobs(JobKind::kMission), 0u);
  EXPECT_TRUE(first.holds(JobKind::kMission, "old", "r1"));
  EXPECT_FALSE(first.holds(JobKind::kMission, "old", "r2"));
  // r2 dies: its lease (3 s, by the database's clock) runs out and r1 takes "new" over.
  std::optional<std::string> taken;
  for (int i = 0; i < 50 && !taken; ++i) {
    taken = first.claim_job(JobKind::kMission, "r1", 60);
    if (!taken) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(taken, "new");
  // The late r2 can no longer write its end; the holder can, once.
  EXPECT_FALSE(second.finish_planning("new", "r2", nullptr, "failed", "{}"));
  const std::string plan = "{}";
  EXPECT_EQ(first.finish_planning("new", "r1", &plan, "ready", ""), 1);
  EXPECT_FALSE(first.finish_planning("new", "r1", &plan, "ready", ""));
  EXPECT_EQ(first.mission("new")->status, "ready");
  EXPECT_EQ(first.latest_plan("new")->version, 1);
}

TEST_P(StoreContract, CampaignJobsAreClaimedAndFinishedOnlyByTheirHolder) {
  Store first(url());
  Store second(url());
  CampaignStore campaigns(first.database());
  campaigns.insert({"c", "{}", "queued", "", 10, 100, {}}, "{}");
  EXPECT_EQ(first.queued_jobs(JobKind::kCampaign), 1u);
  EXPECT_EQ(first.queued_jobs(JobKind::kMission), 0u);
  EXPECT_EQ(second.claim_job(JobKind::kCampaign, "r2", 60), "c");
  EXPECT_FALSE(first.claim_job(JobKind::kCampaign, "r1", 60));
  EXPECT_EQ(campaigns.record("c")->status, "running");
  EXPECT_FALSE(campaigns.finish_done("c", "r1", {{"runs.csv", "x"}}, 200));
  EXPECT_EQ(campaigns.record("c")->status, "running");
  EXPECT_FALSE(campaigns.output("c", "runs.csv"));
  // Stopped at a run boundary (a drain): queued again, for any replica.
  second.requeue(JobKind::kCampaign, "c", "r2");
  EXPECT_EQ(first.claim_job(JobKind::kCampaign, "r1", 60), "c");
  EXPECT_TRUE(campaigns.finish_done("c", "r1", {{"runs.csv", "x"}}, 200));
  EXPECT_EQ(campaigns.record("c")->status, "done");
  EXPECT_EQ(campaigns.output("c", "runs.csv"), "x");
}

TEST_P(StoreContract, RenewedLeasesAreNotTakenOver) {
  Store first(url());
  Store second(url());
  first.insert_mission(mission("a"));
  ASSERT_EQ(first.claim_job(JobKind::kMission, "r1", 3), "a");
  for (int i = 0; i < 5; ++i) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    first.renew_leases(JobKind::kMission, "r1", 3);
    EXPECT_FALSE(second.claim_job(JobKind::kMission, "r2", 3)) << "after " << i + 1 << " s";
  }
}

TEST_P(StoreContract, ARestartedReplicaTakesBackItsOwnClaimsAtOnce) {
  Store store(url());
  store.insert_mission(mission("mine"));
  store.insert_mission(mission("theirs"));
  ASSERT_EQ(store.claim_job(JobKind::kMission, "r1", 600), "mine");
  ASSERT_EQ(store.claim_job(JobKind::kMission, "r2", 600), "theirs");
  const auto requeued = store.requeue_abandoned(JobKind::kMission, "r1");
  if (store.shared()) {
    // Replicas: only r1's own; r2 may be alive.
    EXPECT_EQ(requeued, std::vector<std::string>{"mine"});
    EXPECT_EQ(store.mission("theirs")->status, "planning");
  } else {
    // One process owns a SQLite file: whatever was claimed was this process's predecessor's.
    EXPECT_EQ(requeued.size(), 2u);
  }
  EXPECT_EQ(store.mission("mine")->status, "queued");
}

TEST_P(StoreContract, TelemetryIsStoredOnceWhicheverReplicaGetsIt) {
  Store first(url());
  Store second(url());
  first.insert_mission(mission("m"));
  TelemetryStore a(first.database());
  TelemetryStore b(second.database());
  const std::vector<TelemetryRow> batch = {{1.0, "{\"t\":1}"}, {2.5, "{\"t\":2.5}"}};
  const TelemetryInsert one = a.insert("m", "asv-1", batch);
  const TelemetryInsert two = b.insert("m", "asv-1", batch);
  EXPECT_EQ(one.accepted, 2u);
  EXPECT_EQ(two.accepted, 0u);
  EXPECT_EQ(two.duplicates, 2u);
  ASSERT_TRUE(two.previous_last_t);
  EXPECT_EQ(*two.previous_last_t, 2.5);  // doubles round-trip exactly
  const TelemetryPage page = b.since("m", "asv-1", 1.0, 10);
  ASSERT_EQ(page.samples.size(), 1u);
  EXPECT_EQ(page.samples[0], "{\"t\":2.5}");
}

TEST_P(StoreContract, CommandSequencesStayGaplessWithTwoWritersAtOnce) {
  Store first(url());
  Store second(url());
  first.insert_mission(mission("m"));
  CommandStore a(first.database());
  CommandStore b(second.database());
  std::thread t([&] {
    for (int i = 0; i < 25; ++i) a.append("m", "asv-1", {{"kind", "pause"}});
  });
  for (int i = 0; i < 25; ++i) b.append("m", "asv-1", {{"kind", "resume"}});
  t.join();
  bool more = false;
  const auto all = a.after("m", "asv-1", 0, 100, more);
  ASSERT_EQ(all.size(), 50u);
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i]["seq"], i + 1);
}

TEST_P(StoreContract, AReplanCommitsOnTheVersionItWasPreparedOnOrNotAtAll) {
  Store store(url());
  store.insert_mission(mission("m"));
  plan_once(store, "m");
  ReplanStore replans(store.database());
  int built = 0;
  const auto build = [&](int version) {
    ++built;
    return std::make_pair(std::string("{}"), "{\"v\":" + std::to_string(version) + "}");
  };
  const auto committed = replans.commit("m", "asv-1", "req-1", "{\"a\":1}", 1, build);
  ASSERT_TRUE(committed);
  EXPECT_EQ(committed->plan_version, 2);
  EXPECT_FALSE(committed->replayed);
  // Prepared on version 1 while version 2 was made: nothing stored, nothing built.
  EXPECT_FALSE(replans.commit("m", "asv-2", "req-2", "{}", 1, build));
  EXPECT_EQ(built, 1);
  EXPECT_EQ(store.latest_plan("m")->version, 2);
  // The same request_id again (from another replica): its stored answer.
  const auto again = replans.commit("m", "asv-1", "req-1", "{\"a\":1}", 2, build);
  ASSERT_TRUE(again);
  EXPECT_TRUE(again->replayed);
  EXPECT_EQ(again->answer, "{\"v\":2}");
  EXPECT_EQ(built, 1);
}

TEST_P(StoreContract, MigrationsRunOnceEvenWhenReplicasStartTogether) {
  std::vector<std::thread> starts;
  for (int i = 0; i < 4; ++i) starts.emplace_back([&] { Store s(url()); });
  for (auto& t : starts) t.join();
  Store store(url());
  Statement s(store.database(), "SELECT COUNT(*), MAX(version) FROM schema_migrations");
  ASSERT_TRUE(s.step());
  EXPECT_EQ(s.integer(0), schema_version(store.database()));
  EXPECT_EQ(s.integer(1), schema_version(store.database()));
}

TEST_P(StoreContract, ADatabaseFromANewerServerIsRefusedNotDamaged) {
  {
    Store store(url());
    store.insert_mission(mission("kept"));
    Statement s(store.database(),
                "INSERT INTO schema_migrations (version, applied) VALUES (999, 0)");
    s.step();
  }
  try {
    Store store(url());
    FAIL() << "a schema newer than the server's was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kUnsupported);
    EXPECT_NE(std::string(e.what()).find("999"), std::string::npos) << e.what();
  }
  // Opened without migrations: what the refused start left.
  auto db = GetParam() == "postgresql" ? open_postgres(url()) : open_sqlite(url().substr(7));
  Statement s(*db, "SELECT COUNT(*) FROM missions");
  ASSERT_TRUE(s.step());
  EXPECT_EQ(s.integer(0), 1);
}

INSTANTIATE_TEST_SUITE_P(Backends, StoreContract, ::testing::Values("sqlite", "postgresql"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace waverley::server
