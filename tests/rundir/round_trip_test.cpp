// Every file of a run directory written by its writer and read back by its reader
// (rl/rundir/): config.toml, epochs.csv (and the authors' epoch_stats.csv spellings),
// episodes.csv, contacts.csv, events.jsonl and the checkpoint's blob file. The values are
// chosen to need care: shortest round-trip decimals, exponents, quotes, tabs, a newline and
// non-ASCII text in JSON strings, NaN as an empty cell.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "rl/experiment/binary_io.h"
#include "rl/experiment/experiment_config.h"
#include "rl/rundir/contacts.h"
#include "rl/rundir/episode_terms.h"
#include "rl/rundir/episodes.h"
#include "rl/rundir/epochs.h"
#include "rl/rundir/events.h"
#include "rl/rundir/layout.h"

namespace fragaria::rl {
namespace {

namespace fs = std::filesystem;

class RoundTrip : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fragaria-round-trip-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(std::string_view name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(RoundTrip, EventsJsonl) {
  const std::string note = "a \"quoted\"\tword\nand \xc3\xa2 (a-circumflex)";
  const std::string first = JsonLine(4000, "param")
                                .add("key", "reward.delta1")
                                .add_raw("value", "80.5")
                                .add_raw("previous", "100.0")
                                .add("source", "tui")
                                .add("note", note)
                                .str();
  const std::string second =
      JsonLine(4001, "error").add("rate", 1.0 / 3.0).add("tiny", 2.5e-7).add("n", 7).add("ok", false).str();
  EXPECT_EQ(first,
            "{\"step\":4000,\"type\":\"param\",\"key\":\"reward.delta1\",\"value\":80.5,"
            "\"previous\":100.0,\"source\":\"tui\",\"note\":\"a \\\"quoted\\\"\\tword\\nand "
            "\xc3\xa2 (a-circumflex)\"}");
  write(kEventsFile, first + "\n" + second + "\n");
  const auto events = read_events(dir_);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].step, 4000);
  EXPECT_EQ(events[0].type, "param");
  EXPECT_EQ(events[0].get("note"), note);
  EXPECT_EQ(events[0].get("value"), "80.5");
  EXPECT_EQ(events[0].line, first);
  EXPECT_EQ(events[0].line_number, 1);
  EXPECT_EQ(events[1].get("rate"), "0.3333333333333333");
  EXPECT_EQ(events[1].get("tiny"), "2.5e-07");
  EXPECT_EQ(events[1].get("n"), "7");
  EXPECT_EQ(events[1].get("ok"), "false");
  EXPECT_EQ(std::stod(events[1].get("rate")), 1.0 / 3.0);
  const auto changes = read_live_changes(dir_);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].value, "80.5");
  EXPECT_EQ(changes[0].previous, "100.0");
  EXPECT_THROW(JsonLine(0, "param").add_raw("value", "80,"), std::logic_error);
}

TEST_F(RoundTrip, EpochsCsvOursAndTheAuthorsSpellings) {
  EpochRow a;
  a.epoch = 3960;
  a.success_count = 2;
  a.reset_count = 3;
  a.success_rate = 2.0 / 3.0;
  a.reward = -1234.5678901234567;
  a.collision = 17;
  a.timeout = 1;
  a.first_success = 812;
  a.angle_error = 0.061234567890123;
  EpochRow b = a;
  b.epoch = 7920;
  b.success_rate = 1.0;
  b.collision = 20;
  const std::string rows = format_epoch_row(a) + "\n" + format_epoch_row(b) + "\n";
  for (const bool authors : {false, true}) {
    std::string header = kEpochsHeader;
    if (authors) {
      header.replace(header.find("collision"), 9, kAuthorsCollisionColumn);
      header.replace(header.find("timeout"), 7, kAuthorsTimeoutColumn);
    }
    const fs::path file =
        write(authors ? kAuthorsEpochsFile : kEpochsFile, header + "\n" + rows);
    const EpochsLog log = read_epochs(file, EpochsReading::kFinished);
    ASSERT_EQ(log.rows.size(), 2u) << header;
    EXPECT_EQ(log.steps_per_epoch, 3960);
    for (std::size_t i = 0; i < 2; ++i) {
      const EpochRow& want = i == 0 ? a : b;
      const EpochRow& got = log.rows[i];
      EXPECT_EQ(got.epoch, want.epoch);
      EXPECT_EQ(got.success_count, want.success_count);
      EXPECT_EQ(got.reset_count, want.reset_count);
      EXPECT_EQ(got.success_rate, want.success_rate);  // bit for bit
      EXPECT_EQ(got.reward, want.reward);
      EXPECT_EQ(got.collision, want.collision);
      EXPECT_EQ(got.timeout, want.timeout);
      EXPECT_EQ(got.first_success, want.first_success);
      EXPECT_EQ(got.angle_error, want.angle_error);
    }
    EXPECT_EQ(epoch_value(log.rows[1], authors ? "collsion" : "collision"), 20.0);
    EXPECT_EQ(epoch_value(log.rows[1], "outtime"), 1.0);
  }
}

TEST_F(RoundTrip, EpisodesCsv) {
  EpisodeRecord a;
  a.episode = 12;
  a.seed = 18446744073709551615ull;  // the largest seed
  a.start_step = 2400;
  a.steps = 200;
  a.episode_return = -987.6543210987654;
  a.picks = 2;
  a.targets = 4;
  a.truncated = true;
  a.ee[0] = 0.5712;
  a.ee[1] = -0.2287;
  a.ee[2] = 1e-17;
  a.target[0] = 0.6;
  a.target[2] = 0.30000000000000004;
  a.grasp_correct = true;
  a.mean_angle_error = 0.0634;
  EpisodeRecord b;
  b.episode = 13;
  b.success = b.terminated = true;
  b.mean_angle_error = std::nan("");  // picked nothing: an empty cell
  const fs::path file = write(kEpisodesFile, std::string(kEpisodesHeader) + "\n" +
                                                 format_episode_row(a) + "\n" +
                                                 format_episode_row(b) + "\n");
  const auto rows = read_episodes(file);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(format_episode_row(rows[0]), format_episode_row(a));
  EXPECT_EQ(rows[0].seed, a.seed);
  EXPECT_EQ(rows[0].episode_return, a.episode_return);
  EXPECT_EQ(rows[0].ee[2], 1e-17);
  EXPECT_EQ(rows[0].target[2], 0.30000000000000004);
  EXPECT_TRUE(rows[0].truncated && rows[0].grasp_correct && !rows[0].success);
  EXPECT_TRUE(rows[1].success && rows[1].terminated && !rows[1].truncated);
  EXPECT_TRUE(std::isnan(rows[1].mean_angle_error));
  EXPECT_EQ(format_episode_row(rows[1]), format_episode_row(b));
}

// The newest episodes of a run joined with their reward terms: 25 episodes, the newest 20
// kept; episode_terms.csv lacking one of them (or missing) says so.
TEST_F(RoundTrip, RecentEpisodesJoinTheirTerms) {
  std::string episodes = std::string(kEpisodesHeader) + "\n";
  std::string terms = episode_terms_header() + "\n";
  for (int i = 0; i < 25; ++i) {
    EpisodeRecord e;
    e.episode = i;
    e.steps = 10 + i;
    e.episode_return = -1.5 * i;
    episodes += format_episode_row(e) + "\n";
    EpisodeTerms t;
    t.episode = i;
    t.episode_return = e.episode_return;
    t.sums.distance = -2.0 * i;
    t.sums.truncation = 0.5 * i;
    t.factors.steps = e.steps;
    t.touch_steps[2] = i % 3;
    if (i != 22) terms += format_episode_terms_row(t) + "\n";
  }
  EXPECT_TRUE(read_recent_episodes(dir_, 20).episodes.empty());  // no episodes.csv
  write(kEpisodesFile, episodes);
  RecentEpisodes r = read_recent_episodes(dir_, 20);
  ASSERT_EQ(r.episodes.size(), 20u);
  EXPECT_FALSE(r.with_terms);  // no episode_terms.csv
  EXPECT_EQ(r.episodes.front().episode, 5);
  EXPECT_EQ(r.episodes.back().episode, 24);
  EXPECT_EQ(r.episodes.back().r_dis, 0.0);
  write(kEpisodeTermsFile, terms);
  r = read_recent_episodes(dir_, 20);
  EXPECT_FALSE(r.with_terms);  // episode 22 has no row
  EXPECT_EQ(r.episodes[0].r_dis, -10.0);
  EXPECT_EQ(r.episodes[0].r_tru, 2.5);
  EXPECT_EQ(r.episodes[0].factors.steps, 15);
  EXPECT_EQ(r.episodes[0].touch_steps[2], 2);
  EXPECT_EQ(r.episodes[17].r_dis, 0.0);  // episode 22
  EXPECT_EQ(r.episodes[19].r_dis, -48.0);
  r = read_recent_episodes(dir_, 2);
  ASSERT_EQ(r.episodes.size(), 2u);
  EXPECT_TRUE(r.with_terms);  // 23 and 24 both have rows
  EXPECT_EQ(r.episodes[0].episode_return, -34.5);
}

TEST_F(RoundTrip, ContactsCsv) {
  const ContactRow touch{41, 0, 3, false, false, 0.1 + 0.2, 9};
  const ContactRow pick{57, 1, 0, true, true, 2.5e-7, -1};
  EXPECT_EQ(format_contact_row(pick), "57,1,0,1,1,2.5e-07,-1");
  const fs::path file = write(kContactsFile, std::string(kContactsHeader) + "\n" +
                                                 format_contact_row(touch) + "\n" +
                                                 format_contact_row(pick) + "\n" + "60,1,2,0");
  const auto rows = read_contacts(file);  // the last row, being written, is left out
  ASSERT_EQ(rows.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const ContactRow& want = i == 0 ? touch : pick;
    EXPECT_EQ(rows[i].step, want.step);
    EXPECT_EQ(rows[i].episode, want.episode);
    EXPECT_EQ(rows[i].fruit, want.fruit);
    EXPECT_EQ(rows[i].target, want.target);
    EXPECT_EQ(rows[i].picked, want.picked);
    EXPECT_EQ(rows[i].angle_error, want.angle_error);
    EXPECT_EQ(rows[i].link, want.link);
  }
  write(kContactsFile, std::string(kContactsHeader) + "\n10,0,0,1,1,0.01,finger\n");
  try {
    read_contacts(dir_ / kContactsFile);
    ADD_FAILURE() << "a link that is not a number was read";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), (dir_ / kContactsFile).string() +
                                         ":2: column 'link': 'finger' is not a whole number");
  }
}

TEST_F(RoundTrip, ConfigToml) {
  ExperimentConfig c;
  c.train.algo = "tqc";
  c.train.seed = 7;
  c.train.steps_per_epoch = 1980;
  c.env.reward.delta1 = 80.25;
  c.agent.common.learning_rate = 3e-4;
  const std::string text = config_to_toml(c);
  write(kConfigFile, text);
  const ExperimentConfig back = config_from_toml(text, (dir_ / kConfigFile).string());
  EXPECT_EQ(back.train.algo, "tqc");
  EXPECT_EQ(back.train.seed, 7);
  EXPECT_EQ(back.train.steps_per_epoch, 1980);
  EXPECT_EQ(back.env.reward.delta1, 80.25);
  EXPECT_EQ(back.agent.common.learning_rate, 3e-4);
  EXPECT_EQ(config_to_toml(back), text);  // every setting, as written
}

TEST_F(RoundTrip, CheckpointBlobFile) {
  BlobFile file;
  file.blobs["config"] = "[train]\nseed = 7\n";
  file.blobs["event"] = "{\"step\":50,\"type\":\"checkpoint\",\"epoch\":1}";
  file.blobs["state"] = std::string("\0\1\2\xff", 4);
  const fs::path path = dir_ / kCheckpointDir / kCheckpointFile;
  fs::create_directories(path.parent_path());
  file.save_atomic(path);
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
  const BlobFile back = BlobFile::load(path);
  EXPECT_EQ(back.blobs, file.blobs);
  // One byte changed: refused by its checksum.
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  bytes[bytes.size() / 2] ^= 1;
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_THROW(BlobFile::load(path), std::invalid_argument);
}

}  // namespace
}  // namespace fragaria::rl
