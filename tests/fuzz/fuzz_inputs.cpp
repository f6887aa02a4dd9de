// libFuzzer target for the readers of what a user writes: every input is read as a scene
// (parse_scene, then check_scene), as a --config file (config_from_toml) and as a --schedule
// (parse_schedule, then check_schedule against the default run). Bad input must be refused
// with InputError (exit code 2 in the command); anything else thrown is a fault of ours
// (it would exit 1 and blame no line of the input) and stops the fuzzer, as do the
// sanitisers' findings (address, undefined behaviour, in toml++ too: it is compiled in).
//
// The scene is named as if it were in scenes/, so that the seeds' robot.urdf =
// "robots/panda.urdf" resolves to the project's robot.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <typeinfo>

#include "rl/experiment/experiment_config.h"
#include "rl/experiment/live_params.h"
#include "sim/input/input_error.h"
#include "sim/scene_file.h"

namespace {

using namespace fragaria;

template <class Read>
void expect_only_input_errors(const char* reader, Read read) {
  try {
    read();
  } catch (const InputError&) {
    // Refused with a message naming the input: what bad input gets.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s threw %s, not InputError: %s\n", reader, typeid(e).name(), e.what());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  expect_only_input_errors("the scene reader", [&] {
    const sim::SceneSpec spec = sim::parse_scene(text, FRAGARIA_SOURCE_DIR "/scenes/fuzz.toml");
    (void)sim::check_scene(spec);
  });
  expect_only_input_errors("the config reader", [&] {
    (void)rl::config_from_toml(text, "fuzz.toml");
  });
  expect_only_input_errors("the schedule reader", [&] {
    rl::check_schedule(rl::ExperimentConfig{}, rl::parse_schedule(text, "fuzz.txt"));
  });
  return 0;
}
