#include "render/scene_renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>  // first: it brings GL/gl.h, which glext.h builds on

#include <GL/glext.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "render/gl_context.h"

namespace fragaria::render {
namespace {

const char* const kSceneVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 colour;
uniform mat4 model;
uniform mat3 normal_matrix;
uniform mat4 view_projection;
uniform mat4 light_view_projection;
out vec3 world_position;
out vec3 world_normal;
out vec4 light_clip;
out vec3 vertex_colour;
void main() {
  vec4 world = model * vec4(position, 1.0);
  world_position = world.xyz;
  vertex_colour = colour;
  world_normal = normal_matrix * normal;
  light_clip = light_view_projection * world;
  gl_Position = view_projection * world;
}
)";

const char* const kSceneFragment = R"(#version 330 core
in vec3 world_position;
in vec3 world_normal;
in vec4 light_clip;
in vec3 vertex_colour;
uniform vec3 albedo_linear;
uniform vec3 to_sun;
uniform vec3 camera_position;
uniform float specular_strength;
uniform float shininess;
uniform int use_shadows;
uniform int soft_shadows;
uniform sampler2D shadow_map;
uniform float shadow_texel;
out vec4 fragment;
float lit_fraction(float n_dot_l) {
  if (use_shadows == 0) return 1.0;
  vec3 p = light_clip.xyz / light_clip.w * 0.5 + 0.5;
  if (p.x < 0.0 || p.x > 1.0 || p.y < 0.0 || p.y > 1.0 || p.z > 1.0) return 1.0;
  // Slope-scaled bias against acne on surfaces grazing the light.
  float bias = mix(0.0025, 0.0006, n_dot_l);
  // One depth fetch compared here, or four a texel apart averaged when soft
  // shadows are asked for. Plain fetches rather than a shadow sampler: its
  // hardware-style compare is several times slower on the software rasteriser.
  float reference = p.z - bias;
  if (soft_shadows == 0) return step(reference, texture(shadow_map, p.xy).r);
  float d = 0.5 * shadow_texel;
  float sum = step(reference, texture(shadow_map, p.xy + vec2(-d, -d)).r) +
              step(reference, texture(shadow_map, p.xy + vec2(d, -d)).r) +
              step(reference, texture(shadow_map, p.xy + vec2(-d, d)).r) +
              step(reference, texture(shadow_map, p.xy + vec2(d, d)).r);
  return 0.25 * sum;
}
void main() {
  vec3 n = normalize(world_normal);
  if (!gl_FrontFacing) n = -n;
  float n_dot_l = max(dot(n, to_sun), 0.0);
  float lit = n_dot_l > 0.0 ? lit_fraction(n_dot_l) : 0.0;  // facing away: in its own shadow
  // Sky above, warm ground bounce below: keeps shadowed sides readable.
  float up = 0.5 + 0.5 * n.z;
  vec3 ambient = mix(vec3(0.16, 0.13, 0.11), vec3(0.34, 0.37, 0.42), up);
  vec3 view = normalize(camera_position - world_position);
  vec3 half_vector = normalize(to_sun + view);
  float specular = n_dot_l > 0.0 ? pow(max(dot(n, half_vector), 0.0), shininess) : 0.0;
  // A mesh file's own colour (sRGB) where it has one, else the material's.
  vec3 albedo = vertex_colour.r < 0.0 ? albedo_linear : vertex_colour * vertex_colour;
  vec3 linear = albedo * (ambient + 1.05 * n_dot_l * lit * vec3(1.0, 0.97, 0.92)) +
                specular_strength * specular * lit;
  // Display gamma 2 (sqrt) rather than 2.2: indistinguishable here and much
  // cheaper than pow() per fragment on the software rasteriser.
  fragment = vec4(sqrt(clamp(linear, 0.0, 1.0)), 1.0);
}
)";

const char* const kDepthVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 model;
uniform mat4 light_view_projection;
void main() { gl_Position = light_view_projection * model * vec4(position, 1.0); }
)";

const char* const kDepthFragment = R"(#version 330 core
void main() {}
)";

struct GpuMesh {
  std::weak_ptr<const sim::TriangleMesh> owner;
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei index_count = 0;
  Eigen::AlignedBox3f local_bounds;
};

struct MaterialLook {
  float specular_strength;
  float shininess;
};

MaterialLook material_look(sim::Material material) {
  switch (material) {
    case sim::Material::RipeFruit:
    case sim::Material::UnripeFruit:
      return {0.35f, 40.0f};  // glossy skin
    case sim::Material::ArmLink:
      return {0.25f, 24.0f};
    case sim::Material::Hand:
    case sim::Material::Finger:
      return {0.15f, 16.0f};
    case sim::Material::Leaf:
      return {0.08f, 12.0f};
    default:
      return {0.0f, 8.0f};
  }
}

// The inverse of the shader's display gamma (2).
float srgb_to_linear(std::uint8_t value) {
  return (value / 255.0f) * (value / 255.0f);
}

}  // namespace

Rgb material_colour(sim::Material material) {
  switch (material) {
    case sim::Material::RipeFruit:
      return {205, 28, 32};
    case sim::Material::UnripeFruit:
      return {120, 190, 60};
    case sim::Material::Stalk:
      return {96, 128, 48};
    case sim::Material::Leaf:
      return {44, 112, 40};
    case sim::Material::Soil:
      return {122, 82, 50};
    case sim::Material::Floor:
      return {150, 146, 136};
    case sim::Material::ArmLink:
      return {214, 216, 220};
    case sim::Material::Hand:
      return {70, 72, 78};
    case sim::Material::Finger:
      return {38, 38, 42};
    case sim::Material::Other:
      return {128, 130, 138};
    case sim::Material::Marker:
      return {222, 40, 200};
  }
  return {255, 0, 255};
}

struct SceneRenderer::Impl {
  RenderOptions options;
  std::unique_ptr<Framebuffer> framebuffer;
  GLuint scene_program = 0, depth_program = 0;
  GLuint shadow_texture = 0, shadow_fbo = 0;
  std::unordered_map<const sim::TriangleMesh*, GpuMesh> meshes;

  GLint u_model = -1, u_normal_matrix = -1, u_view_projection = -1, u_light_scene = -1;
  GLint u_albedo = -1, u_to_sun = -1, u_camera = -1, u_specular = -1, u_shininess = -1;
  GLint u_soft_shadows = -1;
  GLint u_use_shadows = -1, u_shadow_map = -1, u_shadow_texel = -1;
  GLint u_depth_model = -1, u_depth_light = -1;

  explicit Impl(const RenderOptions& o) : options(o) {
    GlContext::for_this_thread();
    framebuffer =
        std::make_unique<Framebuffer>(options.width_px, options.height_px, options.samples);
    scene_program = detail::compile_program(kSceneVertex, kSceneFragment, "scene");
    depth_program = detail::compile_program(kDepthVertex, kDepthFragment, "shadow depth");
    u_model = glGetUniformLocation(scene_program, "model");
    u_normal_matrix = glGetUniformLocation(scene_program, "normal_matrix");
    u_view_projection = glGetUniformLocation(scene_program, "view_projection");
    u_light_scene = glGetUniformLocation(scene_program, "light_view_projection");
    u_albedo = glGetUniformLocation(scene_program, "albedo_linear");
    u_to_sun = glGetUniformLocation(scene_program, "to_sun");
    u_camera = glGetUniformLocation(scene_program, "camera_position");
    u_specular = glGetUniformLocation(scene_program, "specular_strength");
    u_shininess = glGetUniformLocation(scene_program, "shininess");
    u_use_shadows = glGetUniformLocation(scene_program, "use_shadows");
    u_shadow_map = glGetUniformLocation(scene_program, "shadow_map");
    u_soft_shadows = glGetUniformLocation(scene_program, "soft_shadows");
    u_shadow_texel = glGetUniformLocation(scene_program, "shadow_texel");
    u_depth_model = glGetUniformLocation(depth_program, "model");
    u_depth_light = glGetUniformLocation(depth_program, "light_view_projection");
    if (options.shadows) make_shadow_map();
  }

  ~Impl() {
    for (auto& [key, mesh] : meshes) release(mesh);
    if (shadow_fbo) glDeleteFramebuffers(1, &shadow_fbo);
    if (shadow_texture) glDeleteTextures(1, &shadow_texture);
    glDeleteProgram(scene_program);
    glDeleteProgram(depth_program);
  }

  void make_shadow_map() {
    const int side = std::clamp(options.shadow_map_px, 64, 8192);
    glGenTextures(1, &shadow_texture);
    glBindTexture(GL_TEXTURE_2D, shadow_texture);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, side, side, 0, GL_DEPTH_COMPONENT,
                 GL_UNSIGNED_INT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_NONE);
    glGenFramebuffers(1, &shadow_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_texture, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("OpenGL: shadow-map framebuffer incomplete");
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    options.shadow_map_px = side;
  }

  static void release(GpuMesh& mesh) {
    glDeleteVertexArrays(1, &mesh.vao);
    glDeleteBuffers(1, &mesh.vbo);
    glDeleteBuffers(1, &mesh.ebo);
  }

  const GpuMesh& upload(const std::shared_ptr<const sim::TriangleMesh>& mesh) {
    auto found = meshes.find(mesh.get());
    if (found != meshes.end()) {
      // Same address but the old mesh died: a new mesh took its place.
      if (!found->second.owner.expired()) return found->second;
      release(found->second);
      meshes.erase(found);
    }
    if (mesh->normals.size() != mesh->vertices.size())
      throw std::invalid_argument("TriangleMesh: " + std::to_string(mesh->normals.size()) +
                                  " normals for " + std::to_string(mesh->vertices.size()) +
                                  " vertices; expected one normal per vertex");
    for (const auto index : mesh->indices)
      if (index >= mesh->vertices.size())
        throw std::invalid_argument("TriangleMesh: index " + std::to_string(index) +
                                    " past the last of " + std::to_string(mesh->vertices.size()) +
                                    " vertices");
    GpuMesh gpu;
    gpu.owner = mesh;
    if (!mesh->colours.empty() && mesh->colours.size() != mesh->vertices.size())
      throw std::invalid_argument("TriangleMesh: " + std::to_string(mesh->colours.size()) +
                                  " colours for " + std::to_string(mesh->vertices.size()) +
                                  " vertices; expected none or one per vertex");
    // Position, normal, colour (a negative red: the material's colour).
    std::vector<float> interleaved;
    interleaved.reserve(mesh->vertices.size() * 9);
    for (std::size_t i = 0; i < mesh->vertices.size(); ++i) {
      gpu.local_bounds.extend(mesh->vertices[i]);
      for (int k = 0; k < 3; ++k) interleaved.push_back(mesh->vertices[i][k]);
      for (int k = 0; k < 3; ++k) interleaved.push_back(mesh->normals[i][k]);
      for (int k = 0; k < 3; ++k)
        interleaved.push_back(mesh->colours.empty() ? -1.0f : mesh->colours[i][k]);
    }
    glGenVertexArrays(1, &gpu.vao);
    glBindVertexArray(gpu.vao);
    glGenBuffers(1, &gpu.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, gpu.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)),
                 interleaved.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 9 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 9 * sizeof(float),
                          reinterpret_cast<const void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, 9 * sizeof(float),
                          reinterpret_cast<const void*>(6 * sizeof(float)));
    glGenBuffers(1, &gpu.ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(mesh->indices.size() * sizeof(std::uint32_t)),
                 mesh->indices.data(), GL_STATIC_DRAW);
    glBindVertexArray(0);
    gpu.index_count = static_cast<GLsizei>(mesh->indices.size());
    return meshes.emplace(mesh.get(), std::move(gpu)).first->second;
  }

  // Drops meshes whose owners died, so the cache does not grow without bound.
  void collect_garbage() {
    for (auto it = meshes.begin(); it != meshes.end();) {
      if (it->second.owner.expired()) {
        release(it->second);
        it = meshes.erase(it);
      } else {
        ++it;
      }
    }
  }

  // An orthographic light frustum around everything but the floor (a large
  // floor would spread the shadow map's texels too thin) and the shadows those
  // objects cast on the floor; the floor outside it is simply lit.
  Eigen::Matrix4f light_view_projection(const std::vector<Eigen::AlignedBox3f>& world_bounds,
                                        const std::vector<sim::VisualInstance>& instances) const {
    Eigen::AlignedBox3f casters, floors;
    for (std::size_t i = 0; i < instances.size(); ++i) {
      if (!instances[i].mesh || world_bounds[i].isEmpty()) continue;
      if (instances[i].material == sim::Material::Floor)
        floors.extend(world_bounds[i]);
      else
        casters.extend(world_bounds[i]);
    }
    if (casters.isEmpty()) casters = floors;
    if (casters.isEmpty()) casters.extend(Eigen::Vector3f::Zero());
    const Eigen::Vector3f to_sun = options.sun_direction.normalized();
    if (!floors.isEmpty() && to_sun.z() > 0.05f) {
      // Where the casters' corners throw their shadows on the floor's top.
      const float floor_z = floors.max().z();
      Eigen::AlignedBox3f shadows = casters;
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3f c =
            casters.corner(static_cast<Eigen::AlignedBox3f::CornerType>(corner));
        const float drop = (c.z() - floor_z) / to_sun.z();
        if (drop > 0.0f) shadows.extend(c - drop * to_sun);
      }
      casters = shadows.intersection(floors.merged(casters));
    }
    const Eigen::Vector3f centre = casters.center();
    const float radius = std::max(0.5f * casters.diagonal().norm(), 0.05f) * 1.05f;
    Camera light;
    light.position = centre + to_sun * (radius * 3.0f);
    light.target = centre;
    light.up = std::abs(to_sun.z()) > 0.99f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitZ();
    const Eigen::Matrix4f view = view_matrix(light);
    const float n = radius * 1.5f, f = radius * 4.5f;  // the sphere spans 2..4 radii from the light
    Eigen::Matrix4f ortho = Eigen::Matrix4f::Identity();
    ortho(0, 0) = 1.0f / radius;
    ortho(1, 1) = 1.0f / radius;
    ortho(2, 2) = -2.0f / (f - n);
    ortho(2, 3) = -(f + n) / (f - n);
    return ortho * view;
  }
};

SceneRenderer::SceneRenderer(const RenderOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}

SceneRenderer::~SceneRenderer() = default;

const RenderOptions& SceneRenderer::options() const {
  return impl_->options;
}
std::size_t SceneRenderer::cached_mesh_count() const {
  return impl_->meshes.size();
}

void SceneRenderer::resize(int width_px, int height_px) {
  GlContext::for_this_thread();
  impl_->framebuffer = std::make_unique<Framebuffer>(width_px, height_px, impl_->options.samples);
  impl_->options.width_px = width_px;
  impl_->options.height_px = height_px;
}

Image SceneRenderer::render(const std::vector<sim::VisualInstance>& instances,
                            const Camera& camera) {
  GlContext::for_this_thread();
  Impl& r = *impl_;
  r.collect_garbage();

  std::vector<const GpuMesh*> gpu(instances.size(), nullptr);
  std::vector<Eigen::Matrix4f> models(instances.size());
  std::vector<Eigen::AlignedBox3f> world_bounds(instances.size());
  for (std::size_t i = 0; i < instances.size(); ++i) {
    if (!instances[i].mesh || instances[i].mesh->indices.empty()) continue;
    gpu[i] = &r.upload(instances[i].mesh);
    models[i] =
        instances[i].pose.matrix() * Eigen::Vector4f(instances[i].scale.x(), instances[i].scale.y(),
                                                     instances[i].scale.z(), 1.0f)
                                         .asDiagonal();
    const auto& local = gpu[i]->local_bounds;
    for (int corner = 0; corner < 8; ++corner)
      world_bounds[i].extend(
          (models[i] *
           local.corner(static_cast<Eigen::AlignedBox3f::CornerType>(corner)).homogeneous())
              .head<3>());
  }

  const Eigen::Matrix4f light = r.light_view_projection(world_bounds, instances);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  // Meshes from other tools may not be consistently wound; draw both sides.
  glDisable(GL_CULL_FACE);

  if (r.options.shadows) {
    glBindFramebuffer(GL_FRAMEBUFFER, r.shadow_fbo);
    glViewport(0, 0, r.options.shadow_map_px, r.options.shadow_map_px);
    glClear(GL_DEPTH_BUFFER_BIT);
    glUseProgram(r.depth_program);
    glUniformMatrix4fv(r.u_depth_light, 1, GL_FALSE, light.data());
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.5f, 2.0f);
    for (std::size_t i = 0; i < instances.size(); ++i) {
      if (!gpu[i] || instances[i].material == sim::Material::Floor) continue;
      glUniformMatrix4fv(r.u_depth_model, 1, GL_FALSE, models[i].data());
      glBindVertexArray(gpu[i]->vao);
      glDrawElements(GL_TRIANGLES, gpu[i]->index_count, GL_UNSIGNED_INT, nullptr);
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
  }

  r.framebuffer->bind();
  const Rgb bg = r.options.background;
  glClearColor(bg[0] / 255.0f, bg[1] / 255.0f, bg[2] / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glUseProgram(r.scene_program);
  const float aspect = static_cast<float>(r.framebuffer->width()) / r.framebuffer->height();
  const Eigen::Matrix4f view_projection = projection_matrix(camera, aspect) * view_matrix(camera);
  glUniformMatrix4fv(r.u_view_projection, 1, GL_FALSE, view_projection.data());
  glUniformMatrix4fv(r.u_light_scene, 1, GL_FALSE, light.data());
  const Eigen::Vector3f to_sun = r.options.sun_direction.normalized();
  glUniform3fv(r.u_to_sun, 1, to_sun.data());
  glUniform3fv(r.u_camera, 1, camera.position.data());
  glUniform1i(r.u_use_shadows, r.options.shadows ? 1 : 0);
  glUniform1i(r.u_shadow_map, 0);
  glUniform1i(r.u_soft_shadows, r.options.soft_shadows ? 1 : 0);
  glUniform1f(r.u_shadow_texel, 1.0f / static_cast<float>(std::max(r.options.shadow_map_px, 1)));
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, r.shadow_texture);
  // Near to far, the floor last: the depth test then rejects hidden fragments
  // before they are shaded (the software rasteriser's main cost is shading).
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < instances.size(); ++i)
    if (gpu[i]) order.push_back(i);
  const auto distance = [&](std::size_t i) {
    return instances[i].material == sim::Material::Floor
               ? std::numeric_limits<float>::infinity()
               : world_bounds[i].exteriorDistance(camera.position);
  };
  std::vector<float> distances(instances.size(), 0.0f);
  for (const std::size_t i : order) distances[i] = distance(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return distances[a] < distances[b]; });
  for (const std::size_t i : order) {
    const Eigen::Matrix3f normal_matrix = models[i].topLeftCorner<3, 3>().inverse().transpose();
    glUniformMatrix4fv(r.u_model, 1, GL_FALSE, models[i].data());
    glUniformMatrix3fv(r.u_normal_matrix, 1, GL_FALSE, normal_matrix.data());
    const Rgb colour = material_colour(instances[i].material);
    glUniform3f(r.u_albedo, srgb_to_linear(colour[0]), srgb_to_linear(colour[1]),
                srgb_to_linear(colour[2]));
    const MaterialLook look = material_look(instances[i].material);
    glUniform1f(r.u_specular, look.specular_strength);
    glUniform1f(r.u_shininess, look.shininess);
    glBindVertexArray(gpu[i]->vao);
    glDrawElements(GL_TRIANGLES, gpu[i]->index_count, GL_UNSIGNED_INT, nullptr);
  }
  glBindVertexArray(0);
  return r.framebuffer->read_rgb();
}

}  // namespace fragaria::render
