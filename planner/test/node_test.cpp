// SPEC §5: executing a Drive, a CE or an APE — they pass control to their
// child — and the CE's retries.
#include "spec_helpers.h"

using namespace instinct;
using namespace instinct::test;

namespace {

// Drive 1 (TR) -> AP 30 -> APE 31 -> Action 10 (actionID 1).
const std::string kChain = plan(
    "A D 1 30 1 0 9 4 0 0 0 0 0 0\n"
    "A P 30\n"
    "A L 31 30 10 1\n"
    "A A 10 1 0\n");

// Drive 1 (TR) -> Competence 20 (AND) -> CE 21 (priority 1, retry limit
// `limit`, releaser `releaser`) -> Action 10 (actionID 1).
std::string retrying(const std::string& limit, const std::string& releaser = "8 4 0 0 0") {
  return plan(
      "A D 1 20 1 0 9 4 0 0 0 0 0 0\n"
      "A C 20 0\n"
      "A E 21 20 10 1 " + limit + " " + releaser + "\n"
      "A A 10 1 0\n");
}

}  // namespace

TEST(Node_Events, ExecutedThenChildThenResultAtEveryLevel) {
  const std::string p = plan(
      "A D 1 20 1 0 9 4 0 0 0 0 0 0\n"
      "A C 20 0\n"
      "A E 21 20 30 1 0 8 4 0 0 0\n"
      "A P 30\n"
      "A L 31 30 10 1\n"
      "A A 10 1 5\n");
  EXPECT_TRACE(trace(p, "cycle\n", true), R"(
    cycle 1
    event sense 9 0
    event executed 1
    event executed 20
    event sense 8 0
    event executed 21
    event executed 30
    event executed 31
    event executed 10
    action 1 5 0 -> S
    event success 10
    event success 31
    event success 30
    event success 21
    event success 20
    event success 1
    result S
  )");
}

TEST(Node_Events, ResultEventFollowsTheChildsResult) {
  struct Case {
    const char* result;
    const char* event;
  };
  for (const Case c : {Case{"F", "fail"}, Case{"P", "in-progress"}, Case{"E", "error"}}) {
    SCOPED_TRACE(c.result);
    auto t = trace(kChain, std::string("action 1 ") + c.result + "\ncycle\n", true);
    const std::string e = c.event;
    EXPECT_TRACE(t, "cycle 1\n"
                    "event sense 9 0\n"
                    "event executed 1\n"
                    "event executed 30\n"
                    "event executed 31\n"
                    "event executed 10\n"
                    "action 1 0 0 -> " + std::string(c.result) + "\n"
                    "event " + e + " 10\n"
                    "event " + e + " 31\n"
                    "event " + e + " 30\n"
                    "event " + e + " 1\n"
                    "result " + std::string(c.result) + "\n");
  }
}

TEST(Node_Counters, ExecutionsAndSuccessesCounted) {
  Loaded<> l(kChain);
  l.run(R"(
    cycle
    action 1 F
    cycle
    action 1 S
    cycle
    action 1 E
    cycle
  )");
  for (uint16_t id : {1, 30, 31, 10}) {
    SCOPED_TRACE(id);
    EXPECT_EQ(l.counters(id).executions, 4u);
    EXPECT_EQ(l.counters(id).successes, 2u);
  }
}

TEST(Node_CeRetry, FailBecomesInProgressUntilLimitThenFail) {
  Loaded<> l(retrying("2"));
  auto t = l.run(R"(
    action 1 F
    cycle 4
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    action 1 0 0 -> F
    result P
    cycle 2
    action 1 0 0 -> F
    result P
    cycle 3
    action 1 0 0 -> F
    result F
    cycle 4
    action 1 0 0 -> F
    result P
  )");
  EXPECT_EQ(l.retryCount(21), 1u);
}

TEST(Node_CeRetry, RetryEmitsInProgressForTheCe) {
  auto t = trace(retrying("1"), "action 1 F\ncycle 2\n", true);
  EXPECT_TRACE(t, R"(
    cycle 1
    event sense 9 0
    event executed 1
    event executed 20
    event sense 8 0
    event executed 21
    event executed 10
    action 1 0 0 -> F
    event fail 10
    event in-progress 21
    event in-progress 20
    event in-progress 1
    result P
    cycle 2
    event sense 9 0
    event executed 1
    event executed 20
    event sense 8 0
    event executed 21
    event executed 10
    action 1 0 0 -> F
    event fail 10
    event fail 21
    event fail 20
    event fail 1
    result F
  )");
}

TEST(Node_CeRetry, ZeroLimitFailsAtOnce) {
  auto t = trace(retrying("0"), "action 1 F\ncycle\n");
  EXPECT_TRACE(t, "cycle 1\naction 1 0 0 -> F\nresult F");
}

TEST(Node_CeRetry, SuccessResetsRetryCount) {
  // One retry used, then SUCCESS: the next run has both retries again.
  auto t = trace(retrying("2"), R"(
    action 1 F
    cycle
    action 1 S
    cycle
    action 1 F
    cycle 3
  )");
  EXPECT_TRACE(only(t, {"result"}), R"(
    result P
    result S
    result P
    result P
    result F
  )");
}

TEST(Node_CeRetry, ErrorLeavesRetryCountAndIsNotRetried) {
  // Limit 1: a FAIL uses the retry; an ERROR is passed up at once (the
  // competence ends with ERROR) and keeps the count, so the next FAIL fails.
  Loaded<> l(retrying("1"));
  auto t = l.run(R"(
    action 1 F
    cycle
    action 1 E
    cycle
    action 1 F
    cycle
  )");
  EXPECT_TRACE(only(t, {"result"}), "result P\nresult E\nresult F");
  EXPECT_EQ(l.retryCount(21), 0u);
}

TEST(Node_CeRetry, InProgressLeavesRetryCount) {
  Loaded<> l(retrying("1"));
  auto t = l.run(R"(
    action 1 F
    cycle
    action 1 P
    cycle
  )");
  EXPECT_EQ(l.retryCount(21), 1u);
  auto t2 = l.run("action 1 F\ncycle\n");
  EXPECT_TRACE(only(t, {"result"}), "result P\nresult P");
  EXPECT_TRACE(t2, "cycle 1\naction 1 0 1 -> F\nresult F");
}

TEST(Node_CeRetry, CountSurvivesTheEndOfItsCompetence) {
  // Limit 2; the CE (sense 1 EQ 0) fails once, then is abandoned when its
  // releaser fails; next time it has one retry left.
  Loaded<> l(retrying("2", "1 0 0 0 0"));
  auto t = l.run(R"(
    action 1 F
    cycle
    sense 1 1
    cycle
    sense 1 0
    cycle 2
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 0
    action 1 0 0 -> F
    result P
    cycle 2
    sense 1 1
    result F
    cycle 3
    sense 1 0
    action 1 0 0 -> F
    result P
    cycle 4
    sense 1 0
    action 1 0 0 -> F
    result F
  )");
}

TEST(Node_CeRetry, CountSurvivesInterruptionOfItsDrive) {
  const std::string p = plan(
      "A D 1 11 2 0 1 0 1 0 0 0 0 0\n"
      "A D 2 20 1 0 9 4 0 0 0 0 0 0\n"
      "A C 20 0\n"
      "A E 21 20 10 1 2 8 4 0 0 0\n"
      "A A 10 1 0\n"
      "A A 11 2 0\n");
  auto t = trace(p, R"(
    action 1 F
    cycle
    sense 1 1
    cycle
    sense 1 0
    cycle 2
  )");
  EXPECT_TRACE(t, R"(
    cycle 1
    sense 1 0
    action 1 0 0 -> F
    result P
    cycle 2
    sense 1 1
    action 2 0 0 -> S
    result S
    cycle 3
    sense 1 0
    action 1 0 0 -> F
    result P
    cycle 4
    sense 1 0
    action 1 0 0 -> F
    result F
  )");
}

TEST(Node_CeRetry, LimitIsIdWide) {
  // 8-bit: limit 255 gives 255 retries; 16-bit: limit 300 gives 300.
  auto t8 = trace(retrying("255"), "action 1 F\ncycle 256\n");
  auto r8 = only(t8, {"result"});
  ASSERT_EQ(r8.size(), 256u);
  EXPECT_EQ(r8[254], "result P");
  EXPECT_EQ(r8[255], "result F");
  auto t16 = trace<uint16_t>(retrying("300"), "action 1 F\ncycle 301\n");
  auto r16 = only(t16, {"result"});
  ASSERT_EQ(r16.size(), 301u);
  EXPECT_EQ(r16[299], "result P");
  EXPECT_EQ(r16[300], "result F");
}
