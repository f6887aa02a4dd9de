// Video output: PNG sequences for folders, a video (or the announced PNG
// fallback) for files, size checks.
#include "render/video.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace fragaria::render {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  const fs::path dir =
      fs::temp_directory_path() / ("fragaria_render_video_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

TEST(VideoTest, FolderGivesNumberedPngs) {
  const fs::path dir = scratch() / "frames/";
  {
    VideoSink sink(dir, 32, 24);
    for (int i = 0; i < 3; ++i) sink.add(Image(32, 24, {std::uint8_t(80 * i), 0, 0}));
    EXPECT_TRUE(sink.png_sequence());
    EXPECT_EQ(sink.frame_count(), 3);
    sink.close();
  }
  EXPECT_TRUE(fs::exists(dir / "frame_000000.png"));
  EXPECT_TRUE(fs::exists(dir / "frame_000002.png"));
  EXPECT_FALSE(fs::exists(dir / "frame_000003.png"));
  const Image last = read_image(dir / "frame_000002.png");
  EXPECT_EQ(last.width, 32);
  EXPECT_EQ(last.at(0, 0)[0], 160);
  fs::remove_all(scratch());
}

TEST(VideoTest, Mp4IsWrittenOrFallsBackWithAMessage) {
  const fs::path path = scratch() / "clip.mp4";
  VideoSink sink(path, 64, 48, 10.0);
  for (int i = 0; i < 10; ++i) sink.add(Image(64, 48, {0, std::uint8_t(20 * i), 200}));
  sink.close();
  if (sink.png_sequence()) {
    EXPECT_FALSE(sink.message().empty());
    EXPECT_TRUE(fs::exists(scratch() / "clip_frames" / "frame_000009.png"));
  } else {
    EXPECT_TRUE(sink.message().empty());
    ASSERT_TRUE(fs::exists(path));
    EXPECT_GT(fs::file_size(path), 100u);
    EXPECT_FALSE(fs::exists(scratch() / ".clip.partial.mp4"));  // renamed into place
  }
  fs::remove_all(scratch());
}

TEST(VideoTest, ASinkNotClosedLeavesNothingBehind) {
  // A failure part way (the sink destroyed without close()): no frames, no partial video and
  // none of the folders it made; a folder that existed before stays.
  const fs::path existing = scratch() / "existing";
  fs::create_directories(existing);
  {
    VideoSink sink(existing / "new" / "deeper/", 32, 24);
    sink.add(Image(32, 24));
    sink.add(Image(32, 24));
    ASSERT_TRUE(fs::exists(existing / "new" / "deeper" / "frame_000001.png"));
  }
  EXPECT_FALSE(fs::exists(existing / "new"));
  EXPECT_TRUE(fs::exists(existing));
  {
    VideoSink sink(existing / "videos" / "clip.mp4", 32, 24);
    sink.add(Image(32, 24));
  }
  EXPECT_FALSE(fs::exists(existing / "videos"));
  EXPECT_TRUE(fs::is_empty(existing));
  fs::remove_all(scratch());
}

TEST(VideoTest, RejectsFramesOfAnotherSize) {
  VideoSink sink(scratch() / "f/", 32, 24);
  EXPECT_THROW(sink.add(Image(24, 32)), std::invalid_argument);
  EXPECT_THROW(VideoSink(scratch() / "g/", 0, 10), std::invalid_argument);
  fs::remove_all(scratch());
}

}  // namespace
}  // namespace fragaria::render
