// `fragaria render`: frames of a picking scene through the OSMesa renderer.
// --scene FILE draws a scene file after a reset (the randomisation of --seed
// applied, the arm at its home pose); with --mark-problems, the layout as written
// even when `scene check` finds problems, a pin over each item that has one (the
// editor's preview); --demo draws the renderer's built-in
// stand-in bed; --run DIR --episode N replays an episode of a training run exactly as it
// happened (actions.bin), checked against episodes.csv, into a video or frames; with
// --checkpoint [FILE] instead a checkpoint's actor acts from that episode's reset (labelled
// as such); --run DIR --in-progress FILE draws an unfinished episode's last state (the TUI's
// frame of the world as the trainer has it).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "render/camera.h"
#include "render/demo_scene.h"
#include "render/image.h"
#include "render/primitives.h"
#include "render/scene_renderer.h"
#include "render/video.h"
#include "rl/experiment/replay.h"
#include "rl/experiment/run_files.h"
#include "rl/experiment/evaluation.h"
#include "rl/experiment/trainer.h"
#include "rl/rundir/actions.h"
#include "sim/picking_env.h"
#include "sim/scene_file.h"
#include "sim/scene_random.h"
#include "sim/world.h"
#include "sim/input/input_error.h"
#include "sim/input/text_file.h"

namespace fragaria::app {
namespace {

struct RenderArgs {
  std::string scene_file;
  std::string run_dir;
  std::int64_t episode = -1;
  std::string in_progress;     // an actions file of one unfinished episode
  bool checkpoint_given = false;
  std::string checkpoint;      // --checkpoint [FILE]: an actor's run from the episode's reset
  bool stochastic = false;
  bool demo = false;
  bool mark_problems = false;
  std::uint64_t seed = 1;
  std::string camera = "three-quarter";
  std::vector<double> camera_position, camera_target;
  double fov_deg = 0.0;
  bool fov_given = false;
  std::string size = "1280x720";
  int samples = 4;
  bool no_shadows = false;
  int orbit_frames = 0;
  bool orbit_given = false;
  double fps = 30.0;
  std::string out;
};

Eigen::Vector3f vector3(const std::vector<double>& v, const char* option) {
  if (v.size() != 3)
    throw InputError(std::string(option) + ": expected three numbers x y z (m), got " +
                                std::to_string(v.size()));
  for (const double x : v)
    if (!std::isfinite(x) || std::abs(x) > 1000.0)
      throw InputError(std::string(option) + " " + std::to_string(x) +
                                  ": expected a finite coordinate within 1000 m");
  return Eigen::Vector3d(v[0], v[1], v[2]).cast<float>();
}

// The item a problem's key path names ("fruits[2].position" -> its position), if any.
std::optional<Eigen::Vector3d> problem_item(const sim::SceneSpec& spec, const std::string& key) {
  for (const std::string prefix : {"fruits[", "leaves["}) {
    if (key.rfind(prefix, 0) != 0) continue;
    const std::size_t index = std::strtoul(key.c_str() + prefix.size(), nullptr, 10);
    if (prefix == "fruits[" && index < spec.fruits.size()) return spec.fruits[index].position_m;
    if (prefix == "leaves[" && index < spec.leaves.size()) return spec.leaves[index].position_m;
  }
  return std::nullopt;
}

// A pin standing on each point: a thin post 12 cm high with a ball on top, magenta.
std::vector<sim::VisualInstance> problem_pins(const std::vector<Eigen::Vector3d>& points) {
  const render::MeshPtr post = render::make_cylinder(12);
  const render::MeshPtr ball = render::make_sphere(10, 16);
  std::vector<sim::VisualInstance> pins;
  for (const auto& p : points) {
    const Eigen::Vector3f base = p.cast<float>();
    sim::VisualInstance v;
    v.material = sim::Material::Marker;
    v.mesh = post;
    v.pose.translation() = base + Eigen::Vector3f(0, 0, 0.085f);
    v.scale = {0.005f, 0.005f, 0.11f};
    pins.push_back(v);
    v.mesh = ball;
    v.pose.translation() = base + Eigen::Vector3f(0, 0, 0.15f);
    v.scale = Eigen::Vector3f::Constant(0.018f);
    pins.push_back(v);
  }
  return pins;
}

// The scene file as written, its problems listed and its items with problems pinned.
std::vector<sim::VisualInstance> scene_with_problems_marked(const std::string& file) {
  const sim::SceneSpec spec =
      sim::parse_scene(input::read_input_file(file, "scene file"), file);  // syntax: still an error
  const auto problems = sim::check_scene(spec);
  std::vector<Eigen::Vector3d> marked;
  for (const auto& p : problems) {
    std::printf("problem: %s\n", p.to_string().c_str());
    if (const auto at = problem_item(spec, p.key_path)) marked.push_back(*at);
  }
  std::vector<sim::VisualInstance> scene;
  try {
    scene = sim::World(spec).visuals();
  } catch (const std::exception& e) {
    throw InputError(file + ": the layout cannot be built to draw it: " + e.what());
  }
  for (auto& pin : problem_pins(marked)) scene.push_back(std::move(pin));
  std::printf("%zu problem(s), %zu item(s) marked\n", problems.size(), marked.size());
  return scene;
}

int run_render(const RenderArgs& args) {
  const int sources = (args.demo ? 1 : 0) + (args.scene_file.empty() ? 0 : 1) +
                      (args.run_dir.empty() ? 0 : 1);
  if (sources != 1)
    throw InputError("render: give exactly one of --scene FILE, --run DIR and --demo");
  if (args.mark_problems && args.scene_file.empty())
    throw InputError("render --mark-problems: give --scene FILE");
  if (!args.run_dir.empty() && (args.episode < 0) == args.in_progress.empty())
    throw InputError("render --run: give --episode N (a row of the run's episodes.csv) "
                                "or --in-progress FILE");
  if ((args.checkpoint_given || args.stochastic) && args.episode < 0)
    throw InputError("render --checkpoint and --stochastic: give --run DIR --episode N");
  if (args.stochastic && !args.checkpoint_given)
    throw InputError("render --stochastic: an actor's replay needs --checkpoint [FILE] "
                                "(the recorded episode is replayed as it happened)");
  const auto [width, height] = render::parse_image_size(args.size);
  if (args.samples < 1 || args.samples > 16)
    throw InputError("--samples " + std::to_string(args.samples) + ": expected 1..16");
  render::Camera camera = render::camera_preset(render::parse_camera_preset(args.camera));
  if (!args.camera_position.empty())
    camera.position = vector3(args.camera_position, "--camera-position");
  if (!args.camera_target.empty()) camera.target = vector3(args.camera_target, "--camera-target");
  if (args.orbit_given && args.orbit_frames < 1)
    throw InputError("--orbit " + std::to_string(args.orbit_frames) +
                                ": expected 1 or more frames");
  if (args.fov_given) {
    if (!(args.fov_deg >= 1.0 && args.fov_deg <= 170.0))
      throw InputError("--fov " + std::to_string(args.fov_deg) +
                                  ": expected 1..170 degrees");
    camera.fov_y_deg = static_cast<float>(args.fov_deg);
  }
  if ((camera.position - camera.target).norm() < 1e-6f)
    throw InputError("camera position and target coincide");

  render::RenderOptions options;
  options.width_px = width;
  options.height_px = height;
  options.samples = args.samples;
  options.shadows = !args.no_shadows;
  render::SceneRenderer renderer(options);
  if (!args.run_dir.empty() && !args.in_progress.empty()) {
    // The world as the trainer had it: the unfinished episode replayed, its last state drawn.
    if (!args.out.ends_with(".png"))
      throw std::invalid_argument("--out '" + args.out + "': the state now is one frame (.png)");
    const auto records = rl::read_episode_actions(args.in_progress);
    if (records.size() != 1)
      throw std::invalid_argument(args.in_progress + ": expected one episode's record, found " +
                                  std::to_string(records.size()));
    render::Image last;
    const rl::EpisodeRecord e = rl::replay_actions(args.run_dir, records.front(), [&](const sim::PickingEnv& env) {
      last = renderer.render(env.world().visuals(), camera);
    });
    render::write_png(last, args.out);
    std::printf("episode %lld at step %lld (%d steps in, %d of %d picked): wrote %s (%dx%d)\n",
                static_cast<long long>(e.episode),
                static_cast<long long>(e.start_step + e.steps), e.steps, e.picks, e.targets,
                args.out.c_str(), width, height);
    return 0;
  }
  if (!args.run_dir.empty()) {
    if (args.out.ends_with(".png"))
      throw InputError("--out '" + args.out +
                                  "': an episode is a video (e.g. ep.mp4) or a DIR/ of frames");
    // The recorded episode is checked against episodes.csv before a frame is drawn: a
    // mismatch leaves no video behind.
    if (!args.checkpoint_given) rl::replay_recorded_episode(args.run_dir, args.episode, {});
    render::VideoSink sink(args.out, width, height, args.fps);
    const auto frame = [&](const sim::PickingEnv& env) {
      sink.add(renderer.render(env.world().visuals(), camera));
    };
    const rl::EpisodeRecord e =
        args.checkpoint_given
            ? rl::replay_episode(args.run_dir, args.episode, !args.stochastic, frame, args.checkpoint)
            : rl::replay_recorded_episode(args.run_dir, args.episode, frame);
    sink.close();
    const std::string actor =
        args.checkpoint.empty() ? args.run_dir + "/checkpoint/checkpoint.bin" : args.checkpoint;
    const std::string what =
        args.checkpoint_given
            ? "not the recorded episode: the actor of " + actor +
                  (args.stochastic ? " (sampled)" : " (mean action)") + " from its reset"
            : "replayed as recorded, matching episodes.csv";
    std::printf("episode %lld (seed %llu), %s: %d steps, return %s, %d of %d picked%s; wrote %d "
                "frames to %s%s\n",
                static_cast<long long>(e.episode), static_cast<unsigned long long>(e.seed),
                what.c_str(), e.steps, rl::format_number(e.episode_return).c_str(), e.picks,
                e.targets, e.success ? ", success" : "", sink.frame_count(),
                sink.output().string().c_str(), sink.png_sequence() ? " (PNG sequence)" : "");
    return 0;
  }
  std::vector<sim::VisualInstance> scene;
  if (args.demo) {
    render::DemoSceneOptions scene_options;
    scene_options.seed = args.seed;
    scene = render::demo_picking_scene(scene_options);
  } else if (args.mark_problems) {
    scene = scene_with_problems_marked(args.scene_file);
  } else {
    // A reset: the spec randomised with the seed, the world built at the home pose.
    const sim::SceneSpec spec = sim::randomise(sim::load_scene(args.scene_file), args.seed);
    const sim::World world(spec);
    scene = world.visuals();
  }

  const bool sequence = args.orbit_frames > 0 || args.out.ends_with('/');
  if (!sequence && !args.out.ends_with(".png"))
    throw InputError("--out '" + args.out +
                                "': one frame is written as .png; give --orbit N for a video or a DIR/ of frames");
  if (!sequence) {
    render::write_png(renderer.render(scene, camera), args.out);
    std::printf("wrote %s (%dx%d)\n", args.out.c_str(), width, height);
    return 0;
  }
  // An orbit around the camera target at the camera's height and distance.
  const int frames = std::max(args.orbit_frames, 1);
  render::VideoSink sink(args.out, width, height, args.fps);
  const Eigen::Vector3f offset = camera.position - camera.target;
  const float radius = offset.head<2>().norm();
  const float start = std::atan2(offset.y(), offset.x());
  for (int i = 0; i < frames; ++i) {
    render::Camera frame_camera = camera;
    const float angle = start + 2.0f * std::numbers::pi_v<float> * static_cast<float>(i) / frames;
    frame_camera.position = camera.target + Eigen::Vector3f(radius * std::cos(angle),
                                                            radius * std::sin(angle), offset.z());
    sink.add(renderer.render(scene, frame_camera));
  }
  sink.close();
  std::printf("wrote %d frames to %s%s\n", sink.frame_count(), sink.output().string().c_str(),
              sink.png_sequence() ? " (PNG sequence)" : "");
  return 0;
}

}  // namespace

void add_render_command(CLI::App& cli, Runner& run) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* command =
      cli.add_subcommand("render", "Draw the picking scene off-screen (OSMesa) to PNG or video");
  command->add_option("--scene", args->scene_file, "Scene file (TOML) to draw after a reset");
  command->add_option("--run", args->run_dir, "Run directory whose episode to replay");
  command->add_option("--episode", args->episode, "Episode of --run to replay (episodes.csv)")
      ->check(integer_at_least(0, "an episode number"));
  command->add_option("--in-progress", args->in_progress,
                      "With --run: an actions file of one unfinished episode; draws its last "
                      "state (the TUI's frame of the world as the trainer has it)");
  CLI::Option* checkpoint = command
      ->add_option("--checkpoint", args->checkpoint,
                   "With --episode: not the recorded episode, but what the actor of this "
                   "checkpoint (default: the run's) does from the episode's reset")
      ->expected(0, 1);
  command->add_flag("--stochastic", args->stochastic,
                    "With --checkpoint: sample the actor's actions (default: the mean action)");
  command->add_flag("--mark-problems", args->mark_problems,
                    "With --scene: draw the layout as written (no randomisation) even if "
                    "`scene check` finds problems, with a magenta pin on each item that has one");
  command->add_flag("--demo", args->demo,
                    "Draw the renderer's built-in stand-in bed and arm instead");
  command->add_option("--seed", args->seed, "Seed of the reset's randomisation")
      ->check(integer_at_least(0, "a seed"))
      ->capture_default_str();
  command->add_option("--camera", args->camera, "Camera preset: front, side, top, three-quarter")
      ->capture_default_str();
  command
      ->add_option("--camera-position", args->camera_position,
                   "Camera position x y z (m), overrides the preset")
      ->expected(3);
  command
      ->add_option("--camera-target", args->camera_target, "Point the camera looks at, x y z (m)")
      ->expected(3);
  command->add_option("--fov", args->fov_deg, "Vertical field of view (degrees, 1..170)")
      ->each([args](const std::string&) { args->fov_given = true; });
  command->add_option("--size", args->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  command->add_option("--samples", args->samples, "Multisamples per pixel (anti-aliasing)")
      ->capture_default_str();
  command->add_flag("--no-shadows", args->no_shadows, "Skip the shadow map");
  command
      ->add_option("--orbit", args->orbit_frames,
                   "Render N frames orbiting the target (video or PNG sequence)")
      ->each([args](const std::string&) { args->orbit_given = true; });
  command->add_option("--fps", args->fps, "Frames per second of a video")->capture_default_str();
  command->add_option("--out", args->out, "Output: frame.png, video.mp4, or DIR/ for numbered PNGs")
      ->required();
  command->callback([args, checkpoint, &run] {
    args->checkpoint_given = checkpoint->count() > 0;
    run = [args] { return run_render(*args); };
  });
}

}  // namespace fragaria::app
