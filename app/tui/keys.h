// Key codes the TUI model understands. The ncurses front end (app/tui/screen.cpp)
// translates its keys into these, so that the model and its tests never see ncurses.
// Printable characters are their own code (ASCII); special keys are above 0x10000.
#pragma once

namespace fragaria::app::tui {

namespace key {
inline constexpr int kTab = '\t';
inline constexpr int kEnter = '\n';
inline constexpr int kEscape = 27;
inline constexpr int kBackspace = 0x10000;
inline constexpr int kUp = 0x10001;
inline constexpr int kDown = 0x10002;
inline constexpr int kLeft = 0x10003;
inline constexpr int kRight = 0x10004;
inline constexpr int kPageUp = 0x10005;
inline constexpr int kPageDown = 0x10006;
inline constexpr int kDelete = 0x10007;
inline constexpr int kBackTab = 0x10008;  // shift-Tab
inline constexpr int kHome = 0x10009;
inline constexpr int kEnd = 0x1000a;
}  // namespace key

}  // namespace fragaria::app::tui
