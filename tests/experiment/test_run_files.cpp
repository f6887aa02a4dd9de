#include "rl/experiment/run_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "rl/experiment/binary_io.h"
#include "rl/rundir/events.h"

namespace fragaria::rl {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("fragaria-test-" + name + "-" +
                                                    std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(RunFiles, AtomicWriteLeavesNoTemporary) {
  const auto dir = fresh_dir("atomic");
  write_file_atomic(dir / "a.txt", "one");
  write_file_atomic(dir / "a.txt", "two");
  EXPECT_EQ(slurp(dir / "a.txt"), "two");
  EXPECT_FALSE(fs::exists(dir / "a.txt.tmp"));
  EXPECT_THROW(write_file_atomic(dir / "missing" / "a.txt", "x"), std::runtime_error);
  fs::remove_all(dir);
}

TEST(RunFiles, LogCutBackToCheckpointedLength) {
  const auto dir = fresh_dir("log");
  std::uint64_t mark = 0;
  {
    auto log = AppendLog::create(dir / "e.csv", "a,b");
    log.write_line("1,2");
    mark = log.bytes();
    EXPECT_EQ(mark, 8u);  // "a,b\n1,2\n"
    log.write_line("3,4");
  }
  {
    auto log = AppendLog::open_at(dir / "e.csv", mark);
    log.write_line("5,6");
  }
  EXPECT_EQ(slurp(dir / "e.csv"), "a,b\n1,2\n5,6\n");
  EXPECT_THROW(AppendLog::open_at(dir / "e.csv", 1000), std::invalid_argument);
  EXPECT_THROW(AppendLog::open_at(dir / "nope.csv", 0), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(RunFiles, JsonLineEscapesAndFormats) {
  JsonLine line(42, "param");
  line.add("key", "reward.\"delta1\"").add("value", 0.1).add("n", 3).add("ok", true);
  EXPECT_EQ(line.str(),
            R"({"step":42,"type":"param","key":"reward.\"delta1\"","value":0.1,"n":3,"ok":true})");
  EXPECT_EQ(format_number(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(format_number(100), "100");
  EXPECT_EQ(format_number(2.5e-7), "2.5e-07");
}

TEST(RunFiles, OutputDirectoryChecks) {
  const auto dir = fresh_dir("out");
  EXPECT_THROW(check_output_directory(dir, false, 0), std::invalid_argument);  // exists
  EXPECT_NO_THROW(check_output_directory(dir, true, 0));
  EXPECT_NO_THROW(check_output_directory(dir / "new", false, 1 << 20));
  EXPECT_TRUE(fs::is_directory(dir / "new"));
  // More than any disk has.
  EXPECT_THROW(check_output_directory(dir / "huge", false, std::uint64_t{1} << 62),
               std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "huge"));  // refused: nothing left behind
  fs::remove_all(dir);
}

TEST(BlobFile, RoundTripAndDamageDetection) {
  const auto dir = fresh_dir("blob");
  BlobFile f;
  f.blobs["agent"] = std::string("\0\1\2", 3);
  f.blobs["state"] = "hello";
  f.save_atomic(dir / "c.bin");
  const BlobFile g = BlobFile::load(dir / "c.bin");
  EXPECT_EQ(g.blobs, f.blobs);
  EXPECT_THROW(g.at("buffer", "c.bin"), std::invalid_argument);
  std::string bytes = slurp(dir / "c.bin");
  bytes[20] ^= 0x5a;
  std::ofstream(dir / "d.bin", std::ios::binary) << bytes;
  EXPECT_THROW(BlobFile::load(dir / "d.bin"), std::invalid_argument);
  std::ofstream(dir / "e.bin", std::ios::binary) << bytes.substr(0, 10);
  EXPECT_THROW(BlobFile::load(dir / "e.bin"), std::invalid_argument);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fragaria::rl
