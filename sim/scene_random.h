// Per-reset randomisation of a scene (SceneSpec::randomisation), as pure deterministic
// functions of the spec and a seed: the same spec and seed give the same scene, bit for bit.
#pragma once

#include <cstdint>

#include "sim/scene_spec.h"

namespace fragaria::sim {

// The layout draw (paper: the plants' y drawn once per layout from [-0.25, 0.25]): each ripe
// fruit's target point gets a y drawn uniformly from [layout_y_min_m, layout_y_max_m],
// redrawn (up to a bounded number of tries, if layout_keep_apart) while its body would
// overlap another fruit's. Its stalk moves with it; x, z, the unripe fruit and the leaves
// stay. With layout_sorted the drawn target points are then handed to the ripe fruit in
// file order, nearest to the world origin first.
SceneSpec draw_layout(const SceneSpec& spec, std::uint64_t seed);

// One reset's scene: if redraw_layout_y, first draw_layout; if reset_orientation, every
// fruit's orientation becomes the identity; then every fruit (ripe and unripe) tilts by an
// angle U[0, fruit_tilt_rad] about a uniformly drawn horizontal axis (applied before its
// orientation, in the world frame) and moves by an offset U[-o, o] per axis (o =
// fruit_offset_m), redrawn (up to a bounded number of tries, if offset_keep_apart) while its
// body would overlap a fruit placed before it. With unripe_shared_offset the unripe fruit
// move together by the last of the offsets drawn after each ripe fruit's. Each leaf moves by
// U[-o, o] per axis (o = leaf_offset_m). Zero ranges draw nothing: a spec without
// randomisation comes back equal.
SceneSpec randomise(const SceneSpec& spec, std::uint64_t seed);

}  // namespace fragaria::sim
