// PNG writing: round trip, atomic (no temporary left), size parsing.
#include "render/image.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace fragaria::render {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("fragaria_render_image_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

TEST(ImageTest, PngRoundTripKeepsPixelsAndLeavesNoTemporary) {
  Image image(5, 3, {10, 20, 30});
  image.set(4, 2, {250, 0, 7});
  const fs::path path = scratch("sub/round.png");
  write_png(image, path);
  const Image back = read_image(path);
  ASSERT_EQ(back.width, 5);
  ASSERT_EQ(back.height, 3);
  EXPECT_EQ(back.at(0, 0), (Rgb{10, 20, 30}));
  EXPECT_EQ(back.at(4, 2), (Rgb{250, 0, 7}));
  int files = 0;
  for (const auto& entry : fs::directory_iterator(path.parent_path())) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "round.png");
  }
  EXPECT_EQ(files, 1);
  fs::remove_all(path.parent_path().parent_path());
}

TEST(ImageTest, ReadingAMissingFileNamesIt) {
  try {
    read_image("/nonexistent/figure.png");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/figure.png"), std::string::npos);
  }
}

TEST(ImageTest, ParsesSizes) {
  EXPECT_EQ(parse_image_size("1280x720"), (std::pair<int, int>{1280, 720}));
  EXPECT_EQ(parse_image_size("64X48"), (std::pair<int, int>{64, 48}));
  for (const char* bad :
       {"1280", "x720", "1280x", "12a0x720", "1280x720x3", "8x8", "99999x10", "-5x100"})
    EXPECT_THROW(parse_image_size(bad), std::invalid_argument) << bad;
}

}  // namespace
}  // namespace fragaria::render
