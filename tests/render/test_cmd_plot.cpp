// `fragaria plot ...` end to end on the fixture runs in tests/data/plots
// (made by make_fixtures.py): images of the requested size, clear errors
// (exit 2) naming missing or empty run directories and files.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/image.h"

namespace fragaria::render {
namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code;
  std::string output;
};

fs::path scratch() {
  const fs::path dir =
      fs::temp_directory_path() / ("fragaria_cmd_plot_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

Result fragaria(const std::string& arguments) {
  const fs::path log = scratch() / "log.txt";
  const std::string command =
      std::string("'") + FRAGARIA_BINARY + "' " + arguments + " > '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

// FRAGARIA_TEST_DATA is set per calling folder by fragaria_test() (tests/render/data
// here), so the fixtures are found from the source root instead.
const std::string kData = std::string(FRAGARIA_SOURCE_DIR) + "/tests/data/plots";

class CmdPlotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string(FRAGARIA_BINARY).empty())
      GTEST_SKIP() << "the fragaria executable is not built";
  }
  void TearDown() override { fs::remove_all(scratch()); }
};

TEST_F(CmdPlotTest, GraspOfSeveralRunsHasOnePanelEach) {
  const fs::path out = scratch() / "fig7.png";
  const Result r = fragaria(
      "plot grasp --runs " + kData + "/sac/seed_1 " + kData + "/tqc/seed_1 " + kData +
      "/tqc/seed_2 --titles SAC TQC TQC2 --panel-size 400x380 --columns 2 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Image image = read_image(out);
  EXPECT_EQ(image.width, 800);
  EXPECT_GT(image.height, 760);
}

TEST_F(CmdPlotTest, CurvesOfGroupsHaveTheRequestedSize) {
  const fs::path out = scratch() / "fig6.png";
  const Result r =
      fragaria("plot curves --group TQC=" + kData + "/tqc --group SAC=" + kData + "/sac/seed_1," +
               kData + "/sac/seed_2 --metric reward --size 700x450 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Image image = read_image(out);
  EXPECT_EQ(image.width, 700);
  EXPECT_EQ(image.height, 450);
}

TEST_F(CmdPlotTest, Figure6FromTheAuthorsLogsHasTwoPanels) {
  // The authors' format (tests/data/authors): a folder of seed folders per method; success
  // rates above 1 are drawn as written, with a note per file.
  const std::string authors = std::string(FRAGARIA_SOURCE_DIR) + "/tests/data/authors/table1";
  const fs::path out = scratch() / "fig6.png";
  Result r = fragaria("plot curves --group TQC=" + authors + "/TQC --group DRFW-TQC=" + authors +
                      "/DRFW-TQC --title 'Figure 6' --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2 groups, 2 panels"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("fragaria plot: note: "), std::string::npos) << r.output;
  Image image = read_image(out);
  EXPECT_EQ(image.width, 1600);  // two panels of the default 800x560, under a title strip
  EXPECT_EQ(image.height, 604);
  // Our run folders and the authors' in one figure, on environment steps.
  r = fragaria("plot curves --group TQC=" + kData + "/tqc --group DRFW-TQC=" + authors +
               "/DRFW-TQC --x steps --metric success_rate --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  image = read_image(out);
  EXPECT_EQ(image.width, 800);
  EXPECT_EQ(image.height, 560);
  r = fragaria("plot curves --group TQC=" + kData + "/tqc --x hours --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--x 'hours'"), std::string::npos) << r.output;
}

// Figure 6's six methods (the authors' format) at a small size: drawn at the size asked;
// a size too small to draw legibly is refused with the smallest size that holds it.
TEST_F(CmdPlotTest, SixMethodsAtSmallSizesOrTheSmallestSizeNamed) {
  const std::string authors = std::string(FRAGARIA_SOURCE_DIR) + "/tests/data/authors/table1";
  std::string groups;
  for (const char* method : {"TQC", "TQC+DL2", "TQC+GFWN", "DRFW-TQC", "SAC", "DDPG"})
    groups += std::string(" --group ") + method + "=" + authors + "/" + method;
  const fs::path out = scratch() / "fig6.png";
  Result r = fragaria("plot curves" + groups + " --size 500x350 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Image image = read_image(out);
  EXPECT_EQ(image.width, 1000);
  EXPECT_EQ(image.height, 350);
  fs::remove(out);
  r = fragaria("plot curves" + groups + " --size 200x150 --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("a panel of 200x150 px is too small"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the smallest size at least 200x150 is "), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// Runs of one group that end at different epochs: the note says how many seeds remain.
TEST_F(CmdPlotTest, RunsOfDifferentLengthsAreNamed) {
  const std::string authors = std::string(FRAGARIA_SOURCE_DIR) + "/tests/data/authors/table1";
  const fs::path group = scratch() / "TQC";
  fs::create_directories(group / "seed_1");
  fs::create_directories(group / "seed_2");
  fs::copy_file(authors + "/TQC/seed_1/epoch_stats.csv", group / "seed_1" / "epoch_stats.csv");
  std::ifstream in(authors + "/TQC/seed_2/epoch_stats.csv");
  std::ofstream short_run(group / "seed_2" / "epoch_stats.csv");
  std::string line;
  for (int row = 0; row <= 10 && std::getline(in, line); ++row) short_run << line << "\n";
  short_run.close();
  const fs::path out = scratch() / "uneven.png";
  const Result r = fragaria("plot curves --group TQC=" + group.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("group TQC: 2 seeds, 1 after epoch 10; no band where one remains"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::exists(out));
}

TEST_F(CmdPlotTest, ConfusionCountsTheKnownContacts) {
  // known/contacts.csv: target 0.01 (below), target 0.05 (at: above), non-target 0.02 (below).
  const fs::path out = scratch() / "fig8.png";
  Result r = fragaria("plot confusion --run " + kData + "/known --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("target 1 / 1, non-target 1 / 0"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out));
  // Only the picks: the target at 0.05 was not picked.
  r = fragaria("plot confusion --picks-only --run " + kData + "/known --out " + out.string());
  EXPECT_NE(r.output.find("target 1 / 0, non-target 1 / 0"), std::string::npos) << r.output;
}

TEST_F(CmdPlotTest, MissingRunDirectoryIsNamed) {
  const Result r = fragaria("plot grasp --run " + kData + "/no_such_run --out " +
                            (scratch() / "x.png").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no_such_run"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(scratch() / "x.png"));
}

TEST_F(CmdPlotTest, EmptyRunFilesAreNamed) {
  for (const std::string& command :
       {"plot grasp --run " + kData + "/empty_run", "plot curves --group A=" + kData + "/empty_run",
        "plot confusion --run " + kData + "/empty_run"}) {
    const Result r = fragaria(command + " --out " + (scratch() / "x.png").string());
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_NE(r.output.find("empty_run/"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("no rows"), std::string::npos) << r.output;
  }
}

TEST_F(CmdPlotTest, RunDirectoryWithoutTheFileIsNamed) {
  fs::create_directories(scratch() / "bare_run");
  const Result r = fragaria("plot confusion --run " + (scratch() / "bare_run").string() +
                            " --out " + (scratch() / "x.png").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("bare_run"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("contacts.csv"), std::string::npos) << r.output;
}

TEST_F(CmdPlotTest, UnknownMetricIsNamed) {
  const Result r = fragaria("plot curves --group A=" + kData +
                            "/known --metric sucess_rate --out " + (scratch() / "x.png").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("sucess_rate"), std::string::npos) << r.output;
}

// --run draws runs side by side: a fork (its events.jsonl: the parent's change at 8,000,
// then its fork line at 16,000 and its own change there) beside its parent; the parent's
// change shares one mark, the fork's start and its change are marked in its colour. A
// learner.csv column is a metric too; an epoch without updates has no point.
TEST_F(CmdPlotTest, RunsSideBySideWithTheForkMarkedAndLearnerColumns) {
  const fs::path parent = scratch() / "a", fork = scratch() / "a-fork1";
  for (const auto& run : {parent, fork}) {
    fs::create_directories(run);
    fs::copy_file(kData + "/tqc/seed_1/epochs.csv", run / "epochs.csv");
    std::ofstream learner(run / "learner.csv");
    learner << "epoch,updates,epoch_updates,critic_loss,actor_loss,alpha_loss,entropy,dl2_term,"
               "alpha,lambda,steps_per_s,updates_per_s\n"
               "4000,0,0,,,,0,0,1,0,100,0\n"
               "8000,3900,3900,2.5,-4,0.1,1.5,0,0.5,0,100,90\n"
               "12000,7900,4000,2.0,-6,0.05,1.25,0,0.25,0,100,90\n";
  }
  const std::string parent_change =
      "{\"step\":8000,\"type\":\"param\",\"key\":\"reward.delta2\",\"value\":3}\n";
  std::ofstream(parent / "events.jsonl") << "{\"step\":0,\"type\":\"start\"}\n" << parent_change;
  std::ofstream(fork / "events.jsonl")
      << "{\"step\":0,\"type\":\"start\"}\n" << parent_change
      << "{\"step\":16000,\"type\":\"fork\",\"parent\":\"" << parent.string()
      << "\",\"epoch\":4,\"checkpoint\":\"x\"}\n"
         "{\"step\":16000,\"type\":\"param\",\"key\":\"reward.delta1\",\"value\":80.0,"
         "\"previous\":100.0,\"source\":\"fork\"}\n";
  const fs::path out = scratch() / "fork.png";
  Result r = fragaria("plot curves --run " + parent.string() + " --run " + fork.string() +
                      " --metric success_rate,critic_loss --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2 groups, 2 panels, 2 live changes, 1 fork point marked"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::exists(out));
  r = fragaria("plot curves --run " + parent.string() + " --metric critic_los --out " +
               out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("or one of learner.csv's: updates, epoch_updates, critic_loss"),
            std::string::npos)
      << r.output;
  fs::remove(fork / "learner.csv");
  r = fragaria("plot curves --run " + parent.string() + " --run " + fork.string() +
               " --metric alpha --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find((fork / "learner.csv").string() + ": no such file"), std::string::npos)
      << r.output;
}

TEST_F(CmdPlotTest, LiveChangesAreMarkedAndCurvesSmoothed) {
  // tqc/seed_1 (epochs every 4,000 steps) with a change at step 18,000 (epoch 4.5) and one
  // undone by a resume from the checkpoint at 24,000; seed_2 changed alike: one mark.
  for (const char* seed : {"seed_1", "seed_2"}) {
    const fs::path run = scratch() / "tqc" / seed;
    fs::create_directories(run);
    fs::copy_file(kData + "/tqc/" + seed + "/epochs.csv", run / "epochs.csv");
    std::ofstream(run / "events.jsonl")
        << "{\"step\":0,\"type\":\"start\"}\n"
           "{\"step\":18000,\"type\":\"param\",\"key\":\"reward.delta1\",\"value\":80,"
           "\"previous\":100,\"source\":\"tui\"}\n"
           "{\"step\":26000,\"type\":\"param\",\"key\":\"reward.delta2\",\"value\":3}\n"
           "{\"step\":24000,\"type\":\"resume\",\"epoch\":6}\n";
  }
  const std::string group = " --group TQC=" + (scratch() / "tqc").string();
  const fs::path out = scratch() / "marked.png", plain = scratch() / "plain.png";
  Result r = fragaria("plot curves" + group + " --smooth 0.6 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 group, 2 panels, 1 live change marked"), std::string::npos)
      << r.output;
  r = fragaria("plot curves" + group + " --smooth 0.6 --no-changes --out " + plain.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("0 live changes marked"), std::string::npos) << r.output;
  const Image marked = read_image(out), unmarked = read_image(plain);
  ASSERT_EQ(marked.width, unmarked.width);
  // The strip of labels above the plots: a 16 px taller title area, so the images differ.
  EXPECT_NE(marked.rgb, unmarked.rgb);
  // Out of [0, 1) and a broken log are bad input, the log named by file and line.
  r = fragaria("plot curves" + group + " --smooth 1 --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--smooth 1: expected a weight in [0, 1)"), std::string::npos)
      << r.output;
  std::ofstream(scratch() / "tqc" / "seed_2" / "events.jsonl", std::ios::app) << "{\"step\":\n";
  r = fragaria("plot curves" + group + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("seed_2/events.jsonl:5: not a flat JSON object"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace fragaria::render
