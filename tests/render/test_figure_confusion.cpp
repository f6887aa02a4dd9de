// Figure 8: counting by hand, and the drawn cells' shades.
#include <gtest/gtest.h>

#include "render/figures.h"

namespace fragaria::render {
namespace {

TEST(FigureConfusionTest, CountsByHand) {
  // target 0.01 -> [0][0]; target 0.06 -> [0][1]; non-target 0.02 -> [1][0];
  // non-target exactly 0.05 -> [1][1] (below means strictly below); target 0.049 -> [0][0].
  const ConfusionCounts c =
      count_confusion({true, true, false, false, true}, {0.01, 0.06, 0.02, 0.05, 0.049});
  EXPECT_EQ(c.cells[0][0], 2);
  EXPECT_EQ(c.cells[0][1], 1);
  EXPECT_EQ(c.cells[1][0], 1);
  EXPECT_EQ(c.cells[1][1], 1);
  EXPECT_EQ(c.total(), 5);
  EXPECT_DOUBLE_EQ(c.percent(0, 0), 40.0);
  EXPECT_DOUBLE_EQ(c.percent(1, 1), 20.0);
  EXPECT_DOUBLE_EQ(ConfusionCounts{}.percent(0, 0), 0.0);
  EXPECT_THROW(count_confusion({true}, {}), std::invalid_argument);
}

TEST(FigureConfusionTest, CellsShadedByShare) {
  ConfusionCounts counts;
  counts.cells = {{{764, 6}, {227, 3}}};
  ConfusionFigureOptions options;
  options.width_px = 600;
  options.height_px = 500;
  ConfusionLayout layout;
  const Image image = plot_confusion(counts, options, &layout);
  EXPECT_EQ(image.width, 600);
  EXPECT_EQ(image.height, 500);
  for (int row = 0; row < 2; ++row)
    for (int column = 0; column < 2; ++column) {
      const auto [x, y, w, h] = layout.cell_rect[row][column];
      // Near the cell's top-left corner, away from the text.
      EXPECT_EQ(image.at(x + 6, y + 6), confusion_shade(counts.percent(row, column) / 100.0))
          << row << column;
    }
  // The biggest share is the darkest.
  EXPECT_LT(confusion_shade(0.764)[0], confusion_shade(0.227)[0]);
  EXPECT_EQ(confusion_shade(0.0), (Rgb{247, 251, 255}));
}

}  // namespace
}  // namespace fragaria::render
