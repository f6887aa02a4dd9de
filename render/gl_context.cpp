#include "render/gl_context.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>  // first: it brings GL/gl.h, which glext.h builds on

#include <GL/glext.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace fragaria::render {

struct GlContext::Impl {
  OSMesaContext context = nullptr;
  // OSMesa insists on a client buffer for its default framebuffer even though
  // everything is drawn into framebuffer objects; a tiny one suffices.
  std::vector<unsigned char> dummy_buffer = std::vector<unsigned char>(4 * 4 * 4);
};

GlContext::GlContext() : impl_(std::make_unique<Impl>()) {
  // Modern shaders need a core profile, which only the attribute-list entry
  // point gives (build-notes: 3.3 works, llvmpipe).
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  impl_->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!impl_->context)
    throw std::runtime_error("OSMesa: cannot create an OpenGL 3.3 core-profile context");
  make_current();
}

GlContext::~GlContext() {
  if (impl_ && impl_->context) OSMesaDestroyContext(impl_->context);
}

void GlContext::make_current() {
  if (!OSMesaMakeCurrent(impl_->context, impl_->dummy_buffer.data(), GL_UNSIGNED_BYTE, 4, 4))
    throw std::runtime_error("OSMesa: cannot make the context current");
}

std::string GlContext::renderer() const {
  const auto* text = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return text ? text : "";
}

std::string GlContext::version() const {
  const auto* text = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return text ? text : "";
}

GlContext& GlContext::for_this_thread() {
  thread_local std::unique_ptr<GlContext> context;
  if (!context)
    context = std::make_unique<GlContext>();
  else if (OSMesaGetCurrentContext() != context->impl_->context)
    context->make_current();
  return *context;
}

Framebuffer::Framebuffer(int width_px, int height_px, int samples)
    : width_px_(width_px), height_px_(height_px), samples_(std::max(samples, 1)) {
  if (width_px <= 0 || height_px <= 0 || width_px > 8192 || height_px > 8192)
    throw std::invalid_argument("framebuffer size " + std::to_string(width_px) + "x" +
                                std::to_string(height_px) + ": expected 1..8192 pixels per side");
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples_ = std::min(samples_, static_cast<int>(max_samples));

  glGenRenderbuffers(1, &colour_rb_);
  glBindRenderbuffer(GL_RENDERBUFFER, colour_rb_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, width_px, height_px);
  glGenRenderbuffers(1, &depth_rb_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_rb_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_DEPTH_COMPONENT24, width_px,
                                   height_px);
  glGenFramebuffers(1, &draw_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("OpenGL: multisampled framebuffer incomplete");

  glGenRenderbuffers(1, &resolve_rb_);
  glBindRenderbuffer(GL_RENDERBUFFER, resolve_rb_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width_px, height_px);
  glGenFramebuffers(1, &resolve_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_rb_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("OpenGL: resolve framebuffer incomplete");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

Framebuffer::~Framebuffer() {
  glDeleteFramebuffers(1, &draw_fbo_);
  glDeleteFramebuffers(1, &resolve_fbo_);
  const GLuint buffers[] = {colour_rb_, depth_rb_, resolve_rb_};
  glDeleteRenderbuffers(3, buffers);
}

void Framebuffer::bind() {
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
  glViewport(0, 0, width_px_, height_px_);
}

Image Framebuffer::read_rgb() {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
  glBlitFramebuffer(0, 0, width_px_, height_px_, 0, 0, width_px_, height_px_, GL_COLOR_BUFFER_BIT,
                    GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  // RGBA is the renderbuffer's own layout (a plain copy for llvmpipe); RGB is
  // packed here while flipping the rows (GL's rows start at the bottom).
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width_px_) * height_px_ * 4);
  glReadPixels(0, 0, width_px_, height_px_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  Image image(width_px_, height_px_);
  for (int y = 0; y < height_px_; ++y) {
    const std::uint8_t* source =
        rgba.data() + static_cast<std::size_t>(height_px_ - 1 - y) * width_px_ * 4;
    std::uint8_t* target = image.rgb.data() + static_cast<std::size_t>(y) * width_px_ * 3;
    for (int x = 0; x < width_px_; ++x) {
      target[3 * x] = source[4 * x];
      target[3 * x + 1] = source[4 * x + 1];
      target[3 * x + 2] = source[4 * x + 2];
    }
  }
  return image;
}

namespace detail {

static GLuint compile_shader(GLenum kind, const char* source, const char* name) {
  const GLuint shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error(std::string("GLSL compile error in ") + name +
                             (kind == GL_VERTEX_SHADER ? " (vertex): " : " (fragment): ") + log);
  }
  return shader;
}

unsigned compile_program(const char* vertex_source, const char* fragment_source, const char* name) {
  const GLuint vertex = compile_shader(GL_VERTEX_SHADER, vertex_source, name);
  const GLuint fragment = compile_shader(GL_FRAGMENT_SHADER, fragment_source, name);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vertex);
  glAttachShader(program, fragment);
  glLinkProgram(program);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    glDeleteProgram(program);
    throw std::runtime_error(std::string("GLSL link error in ") + name + ": " + log);
  }
  return program;
}

}  // namespace detail
}  // namespace fragaria::render
