// contacts.csv, one row per first touch of a fruit by the arm and per pick in a step (the
// confusion matrix's data, docs/run-directory.md): the row, its writer and its reader.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "rl/rundir/layout.h"

namespace fragaria::rl {

struct ContactRow {
  std::int64_t step = 0;  // environment steps so far
  std::int64_t episode = 0;
  int fruit = 0;             // the fruit's index in the scene
  bool target = false;       // the episode's target at that step
  bool picked = false;       // a pick (false: a touch)
  double angle_error = 0.0;  // Eq. 1 at the step (rad)
  int link = -1;             // the arm link that touched it, -1 for a pick
};

inline constexpr const char* kContactsHeader = "step,episode,fruit,target,picked,angle_error,link";
std::string format_contact_row(const ContactRow& row);

// Reads contacts.csv (a live run's row still being written is left out). Throws
// std::invalid_argument naming the file, the line and the column.
std::vector<ContactRow> read_contacts(const std::filesystem::path& file);

}  // namespace fragaria::rl
