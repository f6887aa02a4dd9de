// Frames to a video file (OpenCV VideoWriter) or to a numbered PNG sequence.
// A path ending in '/' (or naming an existing folder) always gives PNGs
// (frame_000000.png, ...). A video codec that is not available falls back to
// PNGs in "<path without extension>_frames/" and says so (message(), stderr).
// The video is written under a temporary name and renamed by close().
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "render/image.h"

namespace fragaria::render {

class VideoSink {
 public:
  // .mp4/.m4v/.mov try mp4v then avc1; .avi tries MJPG then XVID; other
  // extensions try mp4v. Throws std::invalid_argument for a bad size or fps.
  VideoSink(const std::filesystem::path& out, int width_px, int height_px,
            double frames_per_s = 30.0);
  // Without close() (the work failed part way), removes what the sink wrote: the partial
  // video or the frames, and the folders it created.
  ~VideoSink();
  VideoSink(const VideoSink&) = delete;
  VideoSink& operator=(const VideoSink&) = delete;

  // Throws std::invalid_argument when the frame's size differs from the sink's.
  void add(const Image& frame);
  // Finishes the file (renames the video into place). Idempotent.
  void close();

  bool png_sequence() const;
  // The video file, or the folder of PNG frames.
  std::filesystem::path output() const;
  // Why the sink fell back to PNGs; empty otherwise.
  const std::string& message() const;
  int frame_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fragaria::render
