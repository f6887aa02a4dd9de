#include "rl/rundir/contacts.h"

#include <array>
#include <string_view>

#include "rl/experiment/run_files.h"
#include "rl/rundir/number_csv.h"

namespace fragaria::rl {
namespace {
constexpr std::array<std::string_view, 7> kColumns = {"step",   "episode",     "fruit", "target",
                                                      "picked", "angle_error", "link"};
}  // namespace

std::string format_contact_row(const ContactRow& r) {
  return std::to_string(r.step) + "," + std::to_string(r.episode) + "," +
         std::to_string(r.fruit) + "," + (r.target ? "1" : "0") + "," + (r.picked ? "1" : "0") +
         "," + format_number(r.angle_error) + "," + std::to_string(r.link);
}

std::vector<ContactRow> read_contacts(const std::filesystem::path& file) {
  const CsvRows t = read_csv_rows(file, kColumns, true);
  std::vector<ContactRow> out;
  out.reserve(t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    ContactRow r;
    r.step = t.whole(i, 0);
    r.episode = t.whole(i, 1);
    r.fruit = static_cast<int>(t.whole(i, 2));
    r.target = t.whole(i, 3) != 0;
    r.picked = t.whole(i, 4) != 0;
    r.angle_error = t.number(i, 5);
    r.link = static_cast<int>(t.whole(i, 6));
    out.push_back(r);
  }
  return out;
}

}  // namespace fragaria::rl
