// The pure parts of sweeps: lists, planning (crossing, order, overrides,
// transfer dependencies), the manifest format, run status from fabricated run
// directories, attempt records, sbatch script text and Slurm dependencies.
#include "rl/experiment/sweep.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>

namespace fs = std::filesystem;
using namespace fragaria::rl;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("fragaria_test_sweep_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// A resolver that records what it got and rejects one key, like Settings would.
ResolvedConfig fake_resolve(const std::vector<Override>& ov) {
  ResolvedConfig r;
  r.epochs = 111;
  r.steps_per_epoch = 1980;
  for (const auto& o : ov) {
    if (o.key == "bad.key") throw std::invalid_argument(o.origin + ": bad.key: no such setting");
    if (o.key == "train.epochs") r.epochs = std::stoi(o.value);
    r.toml += o.key + "=" + o.value + "\n";
  }
  return r;
}

const char* kEpochsHeader =
    "epoch,success_count,reset_count,success_rate,reward,collision,timeout,first_success,"
    "angle_error\n";

}  // namespace

TEST(SeedList, RangesAndLists) {
  const auto all = parse_seed_list("0-29", "--seeds");
  ASSERT_EQ(all.size(), 30u);
  EXPECT_EQ(all.front(), 0);
  EXPECT_EQ(all.back(), 29);
  EXPECT_EQ(parse_seed_list("0,3,5-7", "--seeds"), (std::vector<std::int64_t>{0, 3, 5, 6, 7}));
  EXPECT_EQ(parse_seed_list("4", "--seeds"), (std::vector<std::int64_t>{4}));
  EXPECT_EQ(parse_seed_list(" 2 , 10-11 ", "--seeds"), (std::vector<std::int64_t>{2, 10, 11}));
}

TEST(SeedList, RejectsBadText) {
  for (const char* bad : {"", "3-1", "1,1", "0-3,2", "a", "-1", "0,,2", "1-", "1.5"}) {
    EXPECT_THROW(parse_seed_list(bad, "--seeds"), std::invalid_argument) << bad;
  }
  try {
    parse_seed_list("0-3,2", "--seeds");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("seed 2 is listed twice"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--seeds"), std::string::npos);
  }
}

TEST(NameList, Methods) {
  EXPECT_EQ(parse_name_list("tqc,tqc+dl2,drfw-tqc", "--methods"),
            (std::vector<std::string>{"tqc", "tqc+dl2", "drfw-tqc"}));
  EXPECT_THROW(parse_name_list("tqc,tqc", "--methods"), std::invalid_argument);
  EXPECT_THROW(parse_name_list("tqc,,sac", "--methods"), std::invalid_argument);
  EXPECT_THROW(parse_name_list("a/b", "--methods"), std::invalid_argument);
}

TEST(GridAxis, Parses) {
  const GridAxis a = parse_grid_axis("gfwn.k=2,4,8,16", "--grid");
  EXPECT_EQ(a.key, "gfwn.k");
  EXPECT_EQ(a.values, (std::vector<std::string>{"2", "4", "8", "16"}));
  EXPECT_THROW(parse_grid_axis("gfwn.k", "--grid"), std::invalid_argument);
  EXPECT_THROW(parse_grid_axis("k=2,4", "--grid"), std::invalid_argument);       // no section
  EXPECT_THROW(parse_grid_axis("gfwn.k=2,2", "--grid"), std::invalid_argument);  // twice
  EXPECT_THROW(parse_grid_axis("gfwn.k=2,,4", "--grid"), std::invalid_argument);
  EXPECT_THROW(parse_grid_axis("train.seed=1,2", "--grid"), std::invalid_argument);
}

TEST(Plan, CrossesMethodsGridAndSeedsInOrder) {
  SweepPlanRequest req;
  req.methods = {"tqc", "drfw-tqc"};
  req.seeds = {0, 5};
  req.scene = "scenes/eight.toml";
  req.sets = {"train.epochs=3", "gfwn.k=99"};
  req.grid = {parse_grid_axis("gfwn.k=2,4", "--grid"),
              parse_grid_axis("dl2.delta=0.1,0.2,0.3", "--grid")};
  const SweepManifest m = plan_sweep(req, fake_resolve);
  ASSERT_EQ(m.runs.size(), 2u * 2u * 3u * 2u);
  // Seeds innermost, then the last grid axis, then the first, then the method.
  EXPECT_EQ(m.runs[0].name, "tqc/gfwn.k=2/dl2.delta=0.1/seed-0");
  EXPECT_EQ(m.runs[1].name, "tqc/gfwn.k=2/dl2.delta=0.1/seed-5");
  EXPECT_EQ(m.runs[2].name, "tqc/gfwn.k=2/dl2.delta=0.2/seed-0");
  EXPECT_EQ(m.runs[6].name, "tqc/gfwn.k=4/dl2.delta=0.1/seed-0");
  EXPECT_EQ(m.runs[12].name, "drfw-tqc/gfwn.k=2/dl2.delta=0.1/seed-0");
  EXPECT_EQ(m.runs[23].name, "drfw-tqc/gfwn.k=4/dl2.delta=0.3/seed-5");
  for (int i = 0; i < 24; ++i) EXPECT_EQ(m.runs[i].index, i);
  const SweepRun& r = m.runs[13];
  EXPECT_EQ(r.method, "drfw-tqc");
  EXPECT_EQ(r.seed, 5);
  EXPECT_EQ(r.group(), "drfw-tqc gfwn.k=2 dl2.delta=0.1");
  EXPECT_EQ(r.run_dir(), "runs/drfw-tqc/gfwn.k=2/dl2.delta=0.1/seed-5");
  EXPECT_EQ(r.epochs, 3);
  // The grid value comes after (and so wins over) the --set of the same key.
  EXPECT_EQ(r.config_toml,
            "train.scene=scenes/eight.toml\ntrain.algo=drfw-tqc\ntrain.seed=5\ntrain.epochs=3\n"
            "gfwn.k=99\ngfwn.k=2\ndl2.delta=0.1\n");
  ASSERT_EQ(r.overrides.size(), 7u);
  EXPECT_EQ(r.overrides[0].origin, "--scene");
  EXPECT_EQ(r.overrides[5].origin, "--grid");
}

TEST(Plan, ResolverErrorsAndBadRequests) {
  SweepPlanRequest req;
  req.methods = {"tqc"};
  req.seeds = {0};
  req.sets = {"bad.key=1"};
  try {
    plan_sweep(req, fake_resolve);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--set"), std::string::npos) << e.what();
  }
  req.sets = {"novalue"};
  EXPECT_THROW(plan_sweep(req, fake_resolve), std::invalid_argument);
  req.sets = {};
  req.grid = {parse_grid_axis("a.b=1", "--grid"), parse_grid_axis("a.b=2", "--grid")};
  EXPECT_THROW(plan_sweep(req, fake_resolve), std::invalid_argument);
  req.grid = {};
  req.methods = {};
  EXPECT_THROW(plan_sweep(req, fake_resolve), std::invalid_argument);
}

TEST(Plan, TransferDependsOnTheSameSeedRunOfTheSource) {
  SweepPlanRequest src_req;
  src_req.methods = {"tqc", "sac"};
  src_req.seeds = {0, 1, 2};
  const SweepManifest src = plan_sweep(src_req, fake_resolve);
  SweepPlanRequest req;
  req.methods = {"sac"};
  req.seeds = {2, 0};
  const SweepManifest m = plan_sweep(req, fake_resolve, &src, "/data/sweeps/four");
  ASSERT_EQ(m.runs.size(), 2u);
  EXPECT_EQ(m.transfer_from, "/data/sweeps/four");
  EXPECT_EQ(m.runs[0].depends_on, 5);  // sac seed 2 is the source's sixth run
  EXPECT_EQ(m.runs[0].transfer_from, "/data/sweeps/four/runs/sac/seed-2");
  EXPECT_EQ(m.runs[1].depends_on, 3);
  req.seeds = {7};
  try {
    plan_sweep(req, fake_resolve, &src, "/data/sweeps/four");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("seed 7"), std::string::npos) << e.what();
  }
}

TEST(Plan, TransferMatchesGridValues) {
  SweepPlanRequest src_req;
  src_req.methods = {"drfw-tqc"};
  src_req.seeds = {0};
  src_req.grid = {parse_grid_axis("gfwn.k=2,4", "--grid")};
  const SweepManifest src = plan_sweep(src_req, fake_resolve);
  SweepPlanRequest req = src_req;
  req.grid = {parse_grid_axis("gfwn.k=4", "--grid")};
  const SweepManifest m = plan_sweep(req, fake_resolve, &src, "/s");
  ASSERT_EQ(m.runs.size(), 1u);
  EXPECT_EQ(m.runs[0].depends_on, 1);
}

TEST(Manifest, RoundTripsEveryField) {
  SweepPlanRequest req;
  req.methods = {"tqc+dl2"};
  req.seeds = {3, 4};
  req.scene = "scenes/four.toml";
  req.sets = {"agent.batch_size=16"};
  req.config_file = "/home/me/configs/authors \"world\".toml";
  req.grid = {parse_grid_axis("dl2.delta1=0.5,1", "--grid")};
  SweepManifest src = plan_sweep(req, fake_resolve);
  SweepManifest m = plan_sweep(req, fake_resolve, &src, "/abs/src");
  // Configuration texts must survive byte for byte, including quotes and '''.
  m.runs[0].config_toml = "[train]\nscene = \"a 'b' \\\"c\\\"\"\nx = 1.5e-07\n";
  m.runs[1].config_toml = "[t]\ns = \"'''\"\n";
  m.workdir = "/home/me/fragaria";
  const SweepManifest back = manifest_from_toml(manifest_to_toml(m), "test");
  EXPECT_EQ(back.scene, m.scene);
  EXPECT_EQ(back.methods, m.methods);
  EXPECT_EQ(back.seeds, m.seeds);
  EXPECT_EQ(back.sets, m.sets);
  ASSERT_EQ(back.grid.size(), 1u);
  EXPECT_EQ(back.grid[0].values, (std::vector<std::string>{"0.5", "1"}));
  EXPECT_EQ(back.transfer_from, "/abs/src");
  EXPECT_EQ(back.config_file, "/home/me/configs/authors \"world\".toml");
  EXPECT_EQ(back.workdir, "/home/me/fragaria");
  ASSERT_EQ(back.runs.size(), m.runs.size());
  for (std::size_t i = 0; i < m.runs.size(); ++i) {
    EXPECT_EQ(back.runs[i].name, m.runs[i].name);
    EXPECT_EQ(back.runs[i].seed, m.runs[i].seed);
    EXPECT_EQ(back.runs[i].grid, m.runs[i].grid);
    EXPECT_EQ(back.runs[i].config_toml, m.runs[i].config_toml);
    EXPECT_EQ(back.runs[i].epochs, m.runs[i].epochs);
    EXPECT_EQ(back.runs[i].steps_per_epoch, m.runs[i].steps_per_epoch);
    EXPECT_EQ(back.runs[i].transfer_from, m.runs[i].transfer_from);
    EXPECT_EQ(back.runs[i].depends_on, m.runs[i].depends_on);
    ASSERT_EQ(back.runs[i].overrides.size(), m.runs[i].overrides.size());
    EXPECT_EQ(back.runs[i].overrides.back().key, "dl2.delta1");
    EXPECT_EQ(back.runs[i].overrides.back().origin, "--grid");
  }
}

TEST(Manifest, RejectsBadFiles) {
  EXPECT_THROW(manifest_from_toml("[sweep]\nversion = 2\nscene = \"\"\n", "m.toml"),
               std::invalid_argument);
  EXPECT_THROW(manifest_from_toml("[sweep\n", "m.toml"), std::invalid_argument);
  const std::string head = "[sweep]\nversion = 1\nscene = \"\"\n";
  const std::string run =
      "name = \"a/seed-0\"\nmethod = \"a\"\nseed = 0\nepochs = 1\nsteps_per_epoch = 1\n"
      "config = \"\"\n";
  EXPECT_NO_THROW(manifest_from_toml(head + "[[run]]\nindex = 0\n" + run, "m.toml"));
  try {
    manifest_from_toml(head + "[[run]]\nindex = 1\n" + run, "m.toml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("run[0].index"), std::string::npos) << e.what();
  }
  EXPECT_THROW(manifest_from_toml(
                   head + "[[run]]\nindex = 0\nname = \"../x\"\n" + run.substr(run.find('\n') + 1),
                   "m.toml"),
               std::invalid_argument);
}

TEST(Manifest, SweepDirectoryAndGroups) {
  const fs::path dir = scratch("dir");
  SweepPlanRequest req;
  req.methods = {"tqc", "sac"};
  req.seeds = {0, 1};
  req.grid = {parse_grid_axis("gfwn.k=2,4", "--grid")};
  const SweepManifest m = plan_sweep(req, fake_resolve);
  write_sweep_directory(dir, m);
  EXPECT_TRUE(fs::exists(dir / "configs/sac/gfwn.k=4/seed-1.toml"));
  EXPECT_THROW(write_sweep_directory(dir, m), std::invalid_argument);
  const auto groups = sweep_groups(dir);
  ASSERT_EQ(groups.size(), 4u);
  EXPECT_EQ(groups[0].name, "tqc gfwn.k=2");
  EXPECT_EQ(groups[3].name, "sac gfwn.k=4");
  EXPECT_EQ(groups[3].method, "sac");
  ASSERT_EQ(groups[3].run_dirs.size(), 2u);
  EXPECT_EQ(groups[3].run_dirs[1], fs::absolute(dir) / "runs/sac/gfwn.k=4/seed-1");
  EXPECT_THROW(read_manifest(dir / "nothing"), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(OverridesOnly, LastValueWinsAndTypesAreGuessed) {
  const ResolvedConfig c = overrides_only_config({{"train.algo", "tqc", "--methods"},
                                                  {"train.epochs", "4", "--set"},
                                                  {"gfwn.k", "2", "--set"},
                                                  {"train.epochs", "5", "--set"},
                                                  {"dl2.on", "true", "--set"},
                                                  {"reward.delta1", "-1.5e3", "--set"}});
  EXPECT_EQ(c.epochs, 5);
  EXPECT_EQ(c.steps_per_epoch, 1980);
  EXPECT_EQ(c.toml,
            "[train]\nalgo = \"tqc\"\nepochs = 5\n\n[gfwn]\nk = 2\n\n[dl2]\non = true\n\n"
            "[reward]\ndelta1 = -1.5e3\n");
  EXPECT_THROW(overrides_only_config({{"train.epochs", "0", "--set"}}), std::invalid_argument);
  EXPECT_THROW(overrides_only_config({{"nosection", "1", "--set"}}), std::invalid_argument);
}

TEST(RunFacts, FromFabricatedRunDirectories) {
  const fs::path dir = scratch("facts");
  EXPECT_FALSE(read_run_facts(dir / "none", 5).exists);

  write(dir / "started/config.toml", "[train]\n");
  write(dir / "started/epochs.csv", kEpochsHeader);
  write(dir / "started/events.jsonl", "{\"step\":0,\"type\":\"start\",\"algo\":\"tqc\"}\n");
  RunFacts f = read_run_facts(dir / "started", 5);
  EXPECT_TRUE(f.exists);
  EXPECT_TRUE(f.has_config);
  EXPECT_FALSE(f.has_checkpoint);
  EXPECT_EQ(f.epochs_done, 0);
  EXPECT_FALSE(f.finished);

  write(dir / "two/epochs.csv",
        std::string(kEpochsHeader) + "100,1,2,0.5,3,0,0,0,0\n200,1,2,0.5,3,0,0,0,0\n");
  write(dir / "two/checkpoint/checkpoint.bin", "x");
  write(dir / "two/events.jsonl",
        "{\"step\":0,\"type\":\"start\"}\n"
        "{\"step\":50,\"type\":\"error\",\"key\":\"reward.delta1\",\"value\":\"x\",\"message\":"
        "\"refused\"}\n"
        "{\"step\":200,\"type\":\"checkpoint\",\"epoch\":2}\n");
  f = read_run_facts(dir / "two", 5);
  EXPECT_TRUE(f.has_checkpoint);
  EXPECT_EQ(f.epochs_done, 2);
  EXPECT_FALSE(f.finished);
  EXPECT_EQ(f.error, "");                                // a refused live change is no failure
  EXPECT_TRUE(read_run_facts(dir / "two", 2).finished);  // every epoch is in epochs.csv

  write(
      dir / "nan/events.jsonl",
      "{\"step\":0,\"type\":\"start\"}\n"
      "{\"step\":300,\"type\":\"error\",\"message\":\"step 300: the critic loss is \\\"nan\\\"\"}\n"
      "{\"step\":300,\"type\":\"chec");  // cut short by a crash
  f = read_run_facts(dir / "nan", 5);
  EXPECT_EQ(f.error, "step 300: the critic loss is \"nan\"");
  write(dir / "nan/events.jsonl",
        "{\"step\":300,\"type\":\"error\",\"message\":\"boom\"}\n{\"step\":200,\"type\":\"resume\","
        "\"epoch\":2}\n");
  EXPECT_EQ(read_run_facts(dir / "nan", 5).error, "");

  write(dir / "done/events.jsonl",
        "{\"step\":0,\"type\":\"start\"}\n{\"step\":500,\"type\":\"finish\",\"epochs\":5}\n");
  EXPECT_TRUE(read_run_facts(dir / "done", 5).finished);
  fs::remove_all(dir);
}

TEST(Attempts, LastRecordOfEachRun) {
  const fs::path dir = scratch("attempts");
  AttemptRecord a;
  a.index = 3;
  a.exit_code = 130;
  a.backend = "local";
  AttemptRecord b;
  b.index = 3;
  b.exit_code = 1;
  b.reason = "step 7: the \"critic\" loss is nan";
  AttemptRecord c;
  c.index = 0;
  c.exit_code = -1;
  c.signal = 9;
  write(dir / "attempts.jsonl", attempt_to_json(a) + "\n" + attempt_to_json(c) +
                                    "\n{\"step\":0,\"type\":\"att\n" + attempt_to_json(b) + "\n");
  const auto last = read_last_attempts(dir);
  ASSERT_EQ(last.size(), 2u);
  EXPECT_EQ(last.at(3).exit_code, 1);
  EXPECT_EQ(last.at(3).reason, b.reason);
  EXPECT_EQ(last.at(0).signal, 9);
  EXPECT_EQ(last.at(0).exit_code, -1);
  fs::remove_all(dir);
}

TEST(Classify, EveryCase) {
  StatusInputs in;
  in.facts.exists = true;
  in.facts.epochs_done = 2;
  in.facts.has_checkpoint = true;

  Classified c = classify_run(in, 5);
  EXPECT_EQ(c.status, RunStatus::Pending);
  EXPECT_EQ(c.detail, "interrupted at epoch 2/5: resumes from its checkpoint");

  in.locked = true;
  c = classify_run(in, 5);
  EXPECT_EQ(c.status, RunStatus::Running);
  EXPECT_EQ(c.detail, "epoch 2/5");
  in.locked = false;

  in.slurm_state = "PENDING";
  in.slurm_reason = "Dependency";
  c = classify_run(in, 5);
  EXPECT_EQ(c.status, RunStatus::Pending);
  EXPECT_EQ(c.detail, "slurm PENDING (Dependency), resumes from epoch 2");
  in.slurm_state = "RUNNING";
  EXPECT_EQ(classify_run(in, 5).status, RunStatus::Running);
  in.slurm_state = "TIMEOUT";
  c = classify_run(in, 5);
  EXPECT_EQ(c.status, RunStatus::Failed);
  EXPECT_EQ(c.detail, "slurm TIMEOUT at epoch 2/5; submit again to resume it");
  in.slurm_state.clear();

  AttemptRecord nan;
  nan.exit_code = 1;
  nan.reason = "step 300: the critic loss is nan";
  in.last = nan;
  c = classify_run(in, 5);
  EXPECT_EQ(c.status, RunStatus::Failed);
  EXPECT_EQ(c.detail, "step 300: the critic loss is nan");

  AttemptRecord killed;
  killed.exit_code = -1;
  killed.signal = 9;
  in.last = killed;
  c = classify_run(in, 5);
  EXPECT_EQ(c.status, RunStatus::Pending);
  EXPECT_EQ(c.detail, "killed by signal 9 at epoch 2/5: resumes from its checkpoint");

  AttemptRecord stopped;
  stopped.exit_code = 130;
  in.last = stopped;
  EXPECT_EQ(classify_run(in, 5).status, RunStatus::Pending);

  in.facts.finished = true;
  c = classify_run(in, 5);
  EXPECT_EQ(c.status, RunStatus::Done);

  StatusInputs fresh;
  fresh.source_status = RunStatus::Pending;
  fresh.source_name = "tqc/seed-0 of /s";
  c = classify_run(fresh, 5);
  EXPECT_EQ(c.status, RunStatus::Pending);
  EXPECT_EQ(c.detail, "not started; waits for tqc/seed-0 of /s");
  fresh.source_status = RunStatus::Failed;
  c = classify_run(fresh, 5);
  EXPECT_EQ(c.status, RunStatus::Failed);
  EXPECT_EQ(c.detail, "its transfer source tqc/seed-0 of /s failed");

  StatusInputs crashed;  // an error event, and no runner record (e.g. a hand-run trainer)
  crashed.facts.exists = true;
  crashed.facts.error = "a network weight became NaN";
  EXPECT_EQ(classify_run(crashed, 5).status, RunStatus::Failed);
}

TEST(Slurm, ArraySpec) {
  EXPECT_EQ(array_spec({0, 1, 2, 4, 6, 7}), "0-2,4,6-7");
  EXPECT_EQ(array_spec({5}), "5");
  EXPECT_EQ(array_spec({0, 2, 4}), "0,2,4");
  EXPECT_EQ(array_spec({}), "");
}

TEST(Slurm, ScriptText) {
  SbatchOptions o;
  o.job_name = "table1";
  o.partition = "cpu";
  o.time_limit = "02:00:00";
  o.cpus_per_task = 1;
  o.mem = "4G";
  o.max_parallel = 2;
  o.dependency = "aftercorr:17";
  const std::string s =
      sbatch_script(o, {0, 1, 2, 4}, "/opt/fragaria it's", "/data/sw", {{"FOO", "a b"}});
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(s.find("\n#SBATCH --job-name=table1\n"), std::string::npos);
  EXPECT_NE(s.find("\n#SBATCH --array=0-2,4%2\n"), std::string::npos);
  EXPECT_NE(s.find("\n#SBATCH --partition=cpu\n"), std::string::npos);
  EXPECT_NE(s.find("\n#SBATCH --time=02:00:00\n"), std::string::npos);
  EXPECT_NE(s.find("\n#SBATCH --mem=4G\n"), std::string::npos);
  EXPECT_NE(s.find("\n#SBATCH --cpus-per-task=1\n"), std::string::npos);
  EXPECT_NE(s.find("\n#SBATCH --dependency=aftercorr:17\n"), std::string::npos);
  EXPECT_NE(s.find("\n#SBATCH --requeue\n"), std::string::npos);
  EXPECT_NE(s.find("\n#SBATCH --output=/data/sw/logs/slurm-%A_%a.out\n"), std::string::npos);
  EXPECT_NE(s.find("\nexport FOO='a b'\n"), std::string::npos);
  EXPECT_NE(s.find("\nexec '/opt/fragaria it'\\''s' sweep task '/data/sw' --index "
                   "\"$SLURM_ARRAY_TASK_ID\"\n"),
            std::string::npos)
      << s;
  // #SBATCH lines must all come before the first command.
  EXPECT_LT(s.rfind("#SBATCH"), s.find("\nset -u"));

  SbatchOptions plain;
  const std::string p = sbatch_script(plain, {3}, "/f", "/d", {});
  EXPECT_EQ(p.find("--partition"), std::string::npos);
  EXPECT_EQ(p.find("--dependency"), std::string::npos);
  EXPECT_NE(p.find("\n#SBATCH --array=3\n"), std::string::npos);
  EXPECT_THROW(sbatch_script(plain, {}, "/f", "/d", {}), std::invalid_argument);
}

TEST(Slurm, Dependencies) {
  std::vector<SweepRun> runs(4);
  for (int i = 0; i < 4; ++i) {
    runs[i].index = i;
    runs[i].name = std::to_string(i);
    runs[i].depends_on = i;  // the same index in the source
  }
  auto done_none = [](int) { return false; };
  auto all_in_42 = [](int) { return std::string("42"); };
  EXPECT_EQ(slurm_dependency(runs, {0, 1, 2, 3}, all_in_42, done_none), "aftercorr:42");
  EXPECT_EQ(slurm_dependency(runs, {0, 1}, all_in_42, [](int) { return true; }), "");
  // One source done: task 1 of 42 may be gone, so wait on the whole array.
  EXPECT_EQ(slurm_dependency(runs, {0, 1}, all_in_42, [](int i) { return i == 1; }), "afterok:42");
  runs[2].depends_on = 3;
  EXPECT_EQ(slurm_dependency(runs, {2}, all_in_42, done_none), "afterok:42");
  runs[2].depends_on = 2;
  auto two_jobs = [](int i) { return std::string(i < 2 ? "42" : "43"); };
  EXPECT_EQ(slurm_dependency(runs, {0, 1, 2, 3}, two_jobs, done_none), "afterok:42:43");
  EXPECT_THROW(slurm_dependency(
                   runs, {0}, [](int) { return std::string(); }, done_none),
               std::invalid_argument);
  runs[0].depends_on = -1;
  EXPECT_EQ(slurm_dependency(
                runs, {0}, [](int) { return std::string(); }, done_none),
            "");
}
