#include "render/video.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <vector>

namespace fragaria::render {

namespace fs = std::filesystem;

struct VideoSink::Impl {
  int width_px = 0, height_px = 0;
  fs::path final_path, temporary_path, frames_folder;
  cv::VideoWriter writer;
  bool png = false, closed = false;
  std::string message;
  int frames = 0;
  std::vector<fs::path> created_folders;  // by this sink, outermost first
};

namespace {

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// The file of frame `index` in a PNG sequence.
std::string frame_name(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06d.png", index);
  return name;
}

// create_directories that reports which folders it made (outermost first).
void make_folders(const fs::path& path, std::vector<fs::path>& created) {
  std::vector<fs::path> missing;
  for (fs::path p = path; !p.empty() && !fs::exists(p); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  fs::create_directories(path);
  created.insert(created.end(), missing.rbegin(), missing.rend());
}

}  // namespace

VideoSink::VideoSink(const fs::path& out, int width_px, int height_px, double frames_per_s)
    : impl_(std::make_unique<Impl>()) {
  if (width_px <= 0 || height_px <= 0)
    throw std::invalid_argument("video size " + std::to_string(width_px) + "x" +
                                std::to_string(height_px) + ": expected positive width and height");
  if (!(frames_per_s > 0.0) || frames_per_s > 1000.0)
    throw std::invalid_argument("video frame rate " + std::to_string(frames_per_s) +
                                ": expected 0 < fps <= 1000");
  Impl& s = *impl_;
  s.width_px = width_px;
  s.height_px = height_px;
  const std::string text = out.string();
  const bool folder =
      (!text.empty() && text.back() == '/') || fs::is_directory(out) || !out.has_extension();
  if (folder) {
    s.png = true;
    s.frames_folder = out;
    make_folders(out, s.created_folders);
    return;
  }
  s.final_path = out;
  if (out.has_parent_path()) make_folders(out.parent_path(), s.created_folders);
  std::string temporary_name = out.stem().string();
  temporary_name.insert(0, 1, '.');
  temporary_name += ".partial";
  temporary_name += out.extension().string();
  s.temporary_path = out.parent_path() / temporary_name;
  const std::string ext = lower_extension(out);
  std::vector<std::string> codecs = {"mp4v", "avc1"};
  if (ext == ".avi") codecs = {"MJPG", "XVID"};
  for (const auto& codec : codecs) {
    const int fourcc = cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]);
    if (s.writer.open(s.temporary_path.string(), cv::CAP_ANY, fourcc, frames_per_s,
                      cv::Size(width_px, height_px), true) &&
        s.writer.isOpened())
      return;
  }
  std::error_code ignored;
  fs::remove(s.temporary_path, ignored);
  s.png = true;
  s.frames_folder = out.parent_path() / (out.stem().string() + "_frames");
  make_folders(s.frames_folder, s.created_folders);
  s.message = "no video codec for " + out.string() + " is available here; writing PNG frames to " +
              s.frames_folder.string() + "/ instead";
  std::cerr << "fragaria: " << s.message << "\n";
}

VideoSink::~VideoSink() {
  Impl& s = *impl_;
  if (s.closed) return;
  // Not closed: the work failed part way, so nothing it wrote is left behind.
  std::error_code ignored;
  if (s.png) {
    for (int i = 0; i < s.frames; ++i) fs::remove(s.frames_folder / frame_name(i), ignored);
  } else {
    s.writer.release();
    fs::remove(s.temporary_path, ignored);
  }
  for (auto it = s.created_folders.rbegin(); it != s.created_folders.rend(); ++it)
    fs::remove(*it, ignored);  // only if empty
}

void VideoSink::add(const Image& frame) {
  Impl& s = *impl_;
  if (s.closed) throw std::runtime_error("video sink: frame added after close()");
  if (frame.width != s.width_px || frame.height != s.height_px)
    throw std::invalid_argument("video frame " + std::to_string(frame.width) + "x" +
                                std::to_string(frame.height) + ": expected " +
                                std::to_string(s.width_px) + "x" + std::to_string(s.height_px));
  if (s.png) {
    write_png(frame, s.frames_folder / frame_name(s.frames));
  } else {
    const cv::Mat rgb(frame.height, frame.width, CV_8UC3,
                      const_cast<std::uint8_t*>(frame.rgb.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    s.writer.write(bgr);
  }
  ++s.frames;
}

void VideoSink::close() {
  Impl& s = *impl_;
  if (s.closed) return;
  s.closed = true;
  if (s.png) return;
  s.writer.release();
  std::error_code error;
  fs::rename(s.temporary_path, s.final_path, error);
  if (error)
    throw std::runtime_error("cannot rename " + s.temporary_path.string() + " to " +
                             s.final_path.string());
}

bool VideoSink::png_sequence() const {
  return impl_->png;
}
fs::path VideoSink::output() const {
  return impl_->png ? impl_->frames_folder : impl_->final_path;
}
const std::string& VideoSink::message() const {
  return impl_->message;
}
int VideoSink::frame_count() const {
  return impl_->frames;
}

}  // namespace fragaria::render
