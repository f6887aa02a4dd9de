// A headless OpenGL 3.3 core-profile context (OSMesa, software llvmpipe: no X
// server or GPU needed) and multisampled off-screen framebuffers read back to
// RGB images. GL headers stay in gl_context.cpp.
//
// A context belongs to one thread: every GL object (framebuffers, meshes,
// shaders) must be made and used on the thread whose context was current when
// it was made. GlContext::for_this_thread() makes one lazily per thread.
#pragma once

#include <memory>
#include <string>

#include "render/image.h"

namespace fragaria::render {

class GlContext {
 public:
  // Creates an OSMesa core-profile 3.3 context and makes it current on the
  // calling thread. Throws std::runtime_error when OSMesa cannot make one.
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  void make_current();
  std::string renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version() const;   // GL_VERSION

  // The calling thread's context, created on first use and made current.
  static GlContext& for_this_thread();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A colour + depth framebuffer with `samples` multisamples (anti-aliasing),
// resolved to a single-sample buffer for readback. Needs a current context.
class Framebuffer {
 public:
  Framebuffer(int width_px, int height_px, int samples = 4);
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  // Binds for drawing and sets the viewport to the whole buffer.
  void bind();
  // Resolves the multisamples and reads the colour back, rows top to bottom.
  Image read_rgb();

  int width() const { return width_px_; }
  int height() const { return height_px_; }
  int samples() const { return samples_; }

 private:
  int width_px_;
  int height_px_;
  int samples_;
  unsigned draw_fbo_ = 0, resolve_fbo_ = 0;
  unsigned colour_rb_ = 0, depth_rb_ = 0, resolve_rb_ = 0;
};

namespace detail {
// Compiles and links a GLSL 330 core program; throws std::runtime_error with
// the driver's log (and `name`) on failure. Returns the program id.
unsigned compile_program(const char* vertex_source, const char* fragment_source, const char* name);
}  // namespace detail

}  // namespace fragaria::render
