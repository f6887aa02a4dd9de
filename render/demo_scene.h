// A stand-in picking scene built from primitives, laid out like the paper's
// bed (ridge along y at x ~ 0.7, fruit hanging at x = 0.6, z ~ 0.3, robot base
// at (0, 0, 0.2), arm folded in roughly the home pose). For benchmarks, tests
// and `fragaria render --demo` until the picking world provides real visuals;
// its arm is drawn from capsules, not from the Panda's kinematics.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/visual.h"

namespace fragaria::render {

struct DemoSceneOptions {
  int ripe_fruit = 4;    // targets (red)
  int unripe_fruit = 2;  // green
  int leaves = 4;
  std::uint64_t seed = 1;  // fruit y positions and reset offsets
};

std::vector<sim::VisualInstance> demo_picking_scene(const DemoSceneOptions& options = {});

}  // namespace fragaria::render
