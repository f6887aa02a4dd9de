// TeamChoice, fed made-up update times: it keeps the faster mode (by the windows' means), probes the other on the
// schedule team_choice.h gives (counted here by hand in windows of 16 updates), switches
// when the probe wins by more than 3 %, and probes early when the machine changes. And the
// phase team's switch that it drives: helpers off, every task on the calling thread.
#include "rl/nn/team_choice.h"
#include "rl/nn/workers.h"

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <set>
#include <thread>
#include <vector>

namespace fragaria::rl::nn {
namespace {

// Runs `updates` updates whose time is seconds(update, team); returns those run solo.
int simulate(TeamChoice& choice, int first, int updates,
             const std::function<double(int, bool)>& seconds) {
  int solo = 0;
  for (int u = first; u < first + updates; ++u) {
    const bool team = choice.team();
    if (!team) ++solo;
    choice.record(seconds(u, team));
  }
  return solo;
}

static_assert(TeamChoice::kWindow == 16 && TeamChoice::kFirstWait == 4);

TEST(TeamChoice, StaysInTheTeamWhileItIsFasterAndProbesLessAndLessOften) {
  TeamChoice choice(true);
  // Windows 1-4 team, 5 a probe (loses: wait 8), 6-13 team, 14 a probe (wait 16), 15-30
  // team, 31 a probe (wait 32): 31 windows, 3 probes of 16 updates.
  const int solo = simulate(choice, 0, 31 * 16, [](int, bool team) { return team ? 1e-3 : 1.9e-3; });
  EXPECT_EQ(solo, 3 * 16);
  EXPECT_EQ(choice.probes(), 3);
  EXPECT_EQ(choice.switches(), 0);
  EXPECT_EQ(choice.wait(), 32);
  EXPECT_TRUE(choice.settled_team());
  EXPECT_TRUE(choice.team());
}

TEST(TeamChoice, TheWaitBetweenProbesStopsAt128Windows) {
  TeamChoice choice(true);
  simulate(choice, 0, 20000 * 16, [](int, bool team) { return team ? 1e-3 : 2e-3; });
  EXPECT_EQ(choice.wait(), TeamChoice::kMaxWait);
  // Waits 4, 8, ..., 128 then 128 each: 4+1 + 8+1 + ... + 128+1 = 258 windows for 6 probes,
  // then one probe per 129 windows over the 19,742 left: 153 more.
  EXPECT_EQ(choice.probes(), 6 + 19742 / 129);
}

TEST(TeamChoice, SwitchesToOneThreadWhenTheTeamIsSlower) {
  TeamChoice choice(true);
  // Windows 1-4 team (1.5 ms), 5 a probe solo (1.0 ms < 0.97 x 1.5): switch, wait 4;
  // windows 6-9 solo, 10 a probe of the team, which loses: wait 8.
  const int solo = simulate(choice, 0, 10 * 16, [](int, bool team) { return team ? 1.5e-3 : 1e-3; });
  EXPECT_FALSE(choice.settled_team());
  EXPECT_EQ(choice.switches(), 1);
  EXPECT_EQ(choice.probes(), 2);
  EXPECT_EQ(choice.wait(), 8);
  EXPECT_EQ(solo, 16 + 4 * 16);  // the probe, then four windows solo
}

TEST(TeamChoice, ADifferenceWithinTheMarginKeepsTheMode) {
  TeamChoice choice(true);
  simulate(choice, 0, 1000 * 16, [](int, bool team) { return team ? 1.0e-3 : 0.98e-3; });
  EXPECT_EQ(choice.switches(), 0);
  EXPECT_TRUE(choice.settled_team());
}

TEST(TeamChoice, TheMeanDecidesNotTheMedian) {
  // Beside a busy process: 9 of every 16 team updates take 2 ms, 7 take 0.5 ms (mean
  // 1.34 ms, median 2 ms); one thread takes 1.5 ms. The team is the faster: it stays.
  TeamChoice stays(true);
  simulate(stays, 0, 200 * 16, [](int u, bool team) {
    return team ? (u % 16 < 9 ? 2e-3 : 0.5e-3) : 1.5e-3;
  });
  EXPECT_EQ(stays.switches(), 0);
  EXPECT_TRUE(stays.settled_team());
  // 7 of 16 at 10 ms and 9 at 1 ms (median 1 ms, mean 4.9 ms) against 1.5 ms: one thread.
  TeamChoice leaves(true);
  simulate(leaves, 0, 5 * 16, [](int u, bool team) {
    return team ? (u % 16 < 7 ? 10e-3 : 1e-3) : 1.5e-3;
  });
  EXPECT_EQ(leaves.switches(), 1);
  EXPECT_FALSE(leaves.settled_team());
}

TEST(TeamChoice, AMachineThatChangesBringsTheProbeForward) {
  TeamChoice choice(true);
  auto quiet = [](int, bool team) { return team ? 1e-3 : 1.9e-3; };
  simulate(choice, 0, 31 * 16, quiet);  // as in the first test: next probe after 32 windows
  ASSERT_EQ(choice.wait(), 32);
  simulate(choice, 31 * 16, 8 * 16, quiet);  // windows 32-39, the reference 1 ms
  // From window 40 a neighbour: the team takes 2 ms, one thread 1.5 ms. Window 40 is more
  // than 15 % slower than the reference: window 41 probes, and the team loses to 1.5 ms.
  auto busy = [](int, bool team) { return team ? 2e-3 : 1.5e-3; };
  simulate(choice, 39 * 16, 2 * 16, busy);
  EXPECT_EQ(choice.switches(), 1);
  EXPECT_FALSE(choice.settled_team());
  EXPECT_EQ(choice.wait(), 4);
  // The neighbour leaves: the team's probes (4 windows on) win back.
  simulate(choice, 41 * 16, 5 * 16, quiet);
  EXPECT_EQ(choice.switches(), 2);
  EXPECT_TRUE(choice.settled_team());
}

TEST(Workers, HelpersSetInactiveLeaveEveryTaskToTheCaller) {
  Workers workers(2);
  auto threads_of_a_long_phase = [&] {
    std::vector<std::thread::id> who(8);
    workers.run(8, [&](int i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      who[static_cast<std::size_t>(i)] = std::this_thread::get_id();
    });
    return std::set<std::thread::id>(who.begin(), who.end());
  };
  workers.set_helpers_active(false);
  EXPECT_FALSE(workers.helpers_active());
  EXPECT_EQ(threads_of_a_long_phase(), std::set<std::thread::id>{std::this_thread::get_id()});
  workers.set_helpers_active(true);
  EXPECT_EQ(threads_of_a_long_phase().size(), 2u);
  EXPECT_FALSE(Workers(1).helpers_active());
}

}  // namespace
}  // namespace fragaria::rl::nn
