// Whether an update's phases use the helper threads, chosen from the updates' own times.
//
// On a quiet machine two threads make an update 1.8x to 1.9x faster than one; beside other
// CPU-bound processes the helper is descheduled and the phases wait for it, and two threads
// can fall below one (docs/performance.md, "Two threads on a shared machine"). Results do not
// depend on the thread count, so a learner may switch at any update. TeamChoice keeps the
// mode (team or solo) that measures faster: the updates' wall times are averaged over windows
// of kWindow updates (the mean, not the median: beside a busy process the team's updates are
// now fast, now slow, and what a run takes is their sum); after a number of windows one
// window runs in the other mode (a probe), and the mode switches when the probe's mean is
// more than kMargin below the last window's.
// A probe that loses doubles the wait before the next (up to kMaxWait windows, so that a
// mode that is twice as slow costs at most 16 of 2,048 updates); a switch, or a window more
// than kChange slower than the first after the last decision (the machine changed), brings
// the next probe forward. Pure bookkeeping: no clock, no threads; the caller times.
#pragma once

#include <array>
#include <cstdint>

namespace fragaria::rl::nn {

class TeamChoice {
 public:
  static constexpr int kWindow = 16;      // updates per measured window
  static constexpr int kFirstWait = 4;    // windows before the first probe, and after a switch
  static constexpr int kMaxWait = 128;    // the longest wait between probes, in windows
  static constexpr double kMargin = 0.03;
  static constexpr double kChange = 0.15;

  /// team: the mode to start in (true when there are helpers).
  explicit TeamChoice(bool team = true) : team_(team) {}

  /// Whether the next update should use the helpers.
  bool team() const { return probing_ ? !team_ : team_; }
  /// The wall time of the update just run, in the mode team() gave for it.
  void record(double seconds);

  /// The mode outside probes, and counts for reports and tests.
  bool settled_team() const { return team_; }
  std::int64_t switches() const { return switches_; }
  std::int64_t probes() const { return probes_; }
  int wait() const { return wait_; }

 private:
  double window_mean() const;
  void decide(double probe_mean);

  bool team_;
  bool probing_ = false;
  std::array<double, kWindow> times_{};
  int filled_ = 0;
  int wait_ = kFirstWait;    // windows between probes now
  int waited_ = 0;           // windows since the last probe or switch
  double last_mean_ = 0;     // the last window's mean in the settled mode
  double reference_ = 0;     // the first such mean after the last decision (0: none yet)
  std::int64_t switches_ = 0, probes_ = 0;
};

}  // namespace fragaria::rl::nn
