// Figure 7: final grasp points in 3D with their projections on the box walls.
// The 3D part is drawn with OpenGL (points, walls, grid, target box) into a
// multisampled framebuffer; ticks, labels, titles and the legend are drawn on
// the read-back image with OpenCV's Hershey fonts.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>  // first: it brings GL/gl.h, which glext.h builds on

#include <GL/glext.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "render/camera.h"
#include "render/figures.h"
#include "render/gl_context.h"
#include "render/plot_ticks.h"
#include "sim/input/input_error.h"

namespace fragaria::render {
namespace {

const char* const kVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec4 colour;
uniform mat4 view_projection;
uniform float point_size;
out vec4 vertex_colour;
void main() {
  gl_Position = view_projection * vec4(position, 1.0);
  gl_PointSize = point_size;
  vertex_colour = colour;
}
)";

const char* const kFragment = R"(#version 330 core
in vec4 vertex_colour;
uniform int round_points;
out vec4 fragment;
void main() {
  if (round_points != 0 && length(gl_PointCoord - vec2(0.5)) > 0.5) discard;
  fragment = vertex_colour;
}
)";

constexpr int kTitleHeightPx = 40;
constexpr int kLegendHeightPx = 46;

struct Vertex {
  float x, y, z, r, g, b, a;
};

Vertex vertex(const Eigen::Vector3d& p, Rgb c, float alpha = 1.0f) {
  return {static_cast<float>(p.x()),
          static_cast<float>(p.y()),
          static_cast<float>(p.z()),
          c[0] / 255.0f,
          c[1] / 255.0f,
          c[2] / 255.0f,
          alpha};
}

cv::Scalar scalar(Rgb c) {
  return cv::Scalar(c[0], c[1], c[2]);
}  // images are RGB

// Draws text centred on `centre` (pixels).
void centred_text(cv::Mat& image, const std::string& text, cv::Point2d centre, double scale,
                  int thickness = 1, Rgb colour = {30, 30, 30}) {
  int baseline = 0;
  const cv::Size size =
      cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
  cv::putText(image, text,
              cv::Point(static_cast<int>(std::lround(centre.x - size.width / 2.0)),
                        static_cast<int>(std::lround(centre.y + size.height / 2.0))),
              cv::FONT_HERSHEY_SIMPLEX, scale, scalar(colour), thickness, cv::LINE_AA);
}

class GlBatch {
 public:
  GlBatch() {
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &vbo_);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<const void*>(3 * sizeof(float)));
    glBindVertexArray(0);
  }
  ~GlBatch() {
    glDeleteBuffers(1, &vbo_);
    glDeleteVertexArrays(1, &vao_);
  }
  void draw(GLenum mode, const std::vector<Vertex>& vertices) {
    if (vertices.empty()) return;
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
                 vertices.data(), GL_STREAM_DRAW);
    glDrawArrays(mode, 0, static_cast<GLsizei>(vertices.size()));
    glBindVertexArray(0);
  }

 private:
  GLuint vao_ = 0, vbo_ = 0;
};

Eigen::AlignedBox3d default_bounds(const std::vector<GraspPanel>& panels) {
  Eigen::AlignedBox3d box;
  for (const auto& panel : panels) {
    for (const auto& point : panel.points) box.extend(point.position_m);
    if (panel.target_region) box.extend(*panel.target_region);
  }
  if (box.isEmpty())
    box = Eigen::AlignedBox3d(Eigen::Vector3d(0.5, -0.3, 0.2), Eigen::Vector3d(0.8, 0.5, 0.4));
  const Eigen::Vector3d span = box.sizes().cwiseMax(0.02);
  const Eigen::Vector3d centre = box.center();
  return Eigen::AlignedBox3d(centre - 0.55 * span, centre + 0.55 * span);
}

// The view of the normalised box [-0.5, 0.5]^3 fitted into the viewport with
// room for tick labels around it.
GraspPanelView make_view(const Eigen::AlignedBox3d& bounds, const GraspFigureOptions& options,
                         int width_px, int height_px) {
  GraspPanelView view;
  view.bounds = bounds;
  view.width_px = width_px;
  view.height_px = height_px;
  const double azimuth = options.azimuth_deg * std::numbers::pi / 180.0;
  const double elevation = options.elevation_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d to_camera(std::cos(elevation) * std::cos(azimuth),
                                  std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  for (int axis = 0; axis < 3; ++axis) view.wall_side[axis] = to_camera[axis] > 0.0 ? 0 : 1;
  Camera camera;
  camera.position = (3.0 * to_camera).cast<float>();
  camera.target = Eigen::Vector3f::Zero();
  camera.up = Eigen::Vector3f::UnitZ();
  const Eigen::Matrix4f view_m = view_matrix(camera);
  Eigen::AlignedBox2f extent;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3f c((corner & 1) ? 0.5f : -0.5f, (corner & 2) ? 0.5f : -0.5f,
                            (corner & 4) ? 0.5f : -0.5f);
    extent.extend((view_m * c.homogeneous()).head<2>());
  }
  const float margin_side = 70.0f, margin_top = 16.0f, margin_bottom = 64.0f;
  const float pixels_per_unit =
      std::min((width_px - 2.0f * margin_side) / extent.sizes().x(),
               (height_px - margin_top - margin_bottom) / extent.sizes().y());
  const float half_w = 0.5f * width_px / pixels_per_unit,
              half_h = 0.5f * height_px / pixels_per_unit;
  const float centre_x = extent.center().x();
  const float centre_y =
      extent.center().y() - 0.5f * (margin_bottom - margin_top) / pixels_per_unit;
  const float near = 1.0f, far = 5.0f;
  Eigen::Matrix4f ortho = Eigen::Matrix4f::Identity();
  ortho(0, 0) = 1.0f / half_w;
  ortho(0, 3) = -centre_x / half_w;
  ortho(1, 1) = 1.0f / half_h;
  ortho(1, 3) = -centre_y / half_h;
  ortho(2, 2) = -2.0f / (far - near);
  ortho(2, 3) = -(far + near) / (far - near);
  view.view_projection = ortho * view_m;
  return view;
}

// A point on the box in normalised coordinates with one coordinate on a side.
Eigen::Vector3d on_side(Eigen::Vector3d p, int axis, int side) {
  p[axis] = side ? 0.5 : -0.5;
  return p;
}

void draw_panel_gl(const GraspPanel& panel, const GraspPanelView& view,
                   const GraspFigureOptions& options, GLuint program, GlBatch& batch) {
  const GLint u_view_projection = glGetUniformLocation(program, "view_projection");
  const GLint u_point_size = glGetUniformLocation(program, "point_size");
  const GLint u_round = glGetUniformLocation(program, "round_points");
  glUseProgram(program);
  glUniformMatrix4fv(u_view_projection, 1, GL_FALSE, view.view_projection.data());
  glUniform1f(u_point_size, 1.0f);
  glUniform1i(u_round, 0);

  const auto wall = [&](int axis) { return view.wall_side[axis] ? 0.5 : -0.5; };
  // Walls (panes): the two vertical ones away from the viewer and the floor.
  std::vector<Vertex> panes;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const Rgb shade = axis == 2 ? Rgb{236, 236, 236} : Rgb{244, 244, 244};
    Eigen::Vector3d corners[4];
    for (int k = 0; k < 4; ++k) {
      corners[k][axis] = wall(axis);
      corners[k][u] = (k == 1 || k == 2) ? 0.5 : -0.5;
      corners[k][v] = (k >= 2) ? 0.5 : -0.5;
    }
    for (int k : {0, 1, 2, 0, 2, 3}) panes.push_back(vertex(corners[k], shade));
  }
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  batch.draw(GL_TRIANGLES, panes);

  // Grid lines at the ticks on each wall, the walls' edges, the target's
  // outline on each wall.
  std::vector<Vertex> grid, edges;
  const Rgb grid_colour{206, 206, 206}, edge_colour{120, 120, 120};
  for (int axis = 0; axis < 3; ++axis) {
    const double lo = view.bounds.min()[axis], hi = view.bounds.max()[axis];
    for (const double tick : nice_ticks(lo, hi, 5)) {
      const double t = (tick - lo) / (hi - lo) - 0.5;
      for (int other = 0; other < 3; ++other) {
        if (other == axis) continue;
        const int free_axis = 3 - axis - other;  // the line runs along this one
        Eigen::Vector3d a = Eigen::Vector3d::Zero();
        a[axis] = t;
        a[other] = wall(other);
        a[free_axis] = -0.5;
        Eigen::Vector3d b = a;
        b[free_axis] = 0.5;
        grid.push_back(vertex(a, grid_colour));
        grid.push_back(vertex(b, grid_colour));
      }
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (const double su : {-0.5, 0.5})
      for (const double sv : {-0.5, 0.5}) {
        // An edge along `axis` is a pane edge when it lies on at least one wall.
        const bool on_u_wall = su == wall(u), on_v_wall = sv == wall(v);
        if (!on_u_wall && !on_v_wall) continue;
        Eigen::Vector3d a, b;
        a[axis] = -0.5;
        b[axis] = 0.5;
        a[u] = b[u] = su;
        a[v] = b[v] = sv;
        edges.push_back(vertex(a, edge_colour));
        edges.push_back(vertex(b, edge_colour));
      }
  }
  std::vector<Vertex> target_outline, target_box;
  if (panel.target_region) {
    const Eigen::Vector3d lo = view.normalised(panel.target_region->min());
    const Eigen::Vector3d hi = view.normalised(panel.target_region->max());
    for (int axis = 0; axis < 3; ++axis) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (const double su : {lo[u], hi[u]})
        for (const double sv : {lo[v], hi[v]}) {
          Eigen::Vector3d a, b;
          a[axis] = lo[axis];
          b[axis] = hi[axis];
          a[u] = b[u] = su;
          a[v] = b[v] = sv;
          target_box.push_back(vertex(a, kTargetRegionColour));
          target_box.push_back(vertex(b, kTargetRegionColour));
          // The same edge flattened onto the two walls it is parallel to.
          for (const int flat : {u, v}) {
            target_outline.push_back(
                vertex(on_side(a, flat, view.wall_side[flat]), kTargetRegionColour, 0.55f));
            target_outline.push_back(
                vertex(on_side(b, flat, view.wall_side[flat]), kTargetRegionColour, 0.55f));
          }
        }
    }
  }
  batch.draw(GL_LINES, grid);
  batch.draw(GL_LINES, edges);

  // Projections: flat on the walls, behind everything in 3D.
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  batch.draw(GL_LINES, target_outline);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glUniform1i(u_round, 1);
  glUniform1f(u_point_size, options.projection_point_size_px);
  std::vector<Vertex> projections;
  projections.reserve(panel.points.size() * 3);
  const std::pair<int, Rgb> planes[] = {
      {2, kProjectionXyColour}, {1, kProjectionXzColour}, {0, kProjectionYzColour}};
  for (const auto& [axis, colour] : planes)
    for (const auto& point : panel.points)
      projections.push_back(vertex(
          on_side(view.normalised(point.position_m), axis, view.wall_side[axis]), colour, 0.55f));
  batch.draw(GL_POINTS, projections);
  glDisable(GL_BLEND);

  // The 3D points, depth-tested; incorrect first so red stays visible where they mix.
  glEnable(GL_DEPTH_TEST);
  glClear(GL_DEPTH_BUFFER_BIT);
  glUniform1i(u_round, 0);
  glUniform1f(u_point_size, 1.0f);
  batch.draw(GL_LINES, target_box);
  glUniform1i(u_round, 1);
  glUniform1f(u_point_size, options.point_size_px);
  std::vector<Vertex> points;
  points.reserve(panel.points.size());
  for (const bool correct : {false, true})
    for (const auto& point : panel.points)
      if (point.correct == correct)
        points.push_back(
            vertex(view.normalised(point.position_m), correct ? kCorrectColour : kIncorrectColour));
  batch.draw(GL_POINTS, points);
  glDisable(GL_PROGRAM_POINT_SIZE);
}

void draw_panel_text(cv::Mat& image, const GraspPanel& panel, const GraspPanelView& view) {
  const auto pixel = [&](const Eigen::Vector3d& normalised) {
    const auto p = project_to_pixel(view.view_projection, view.width_px, view.height_px,
                                    normalised.cast<float>());
    return cv::Point2d(p->x() + view.origin_x_px, p->y() + view.origin_y_px);
  };
  const cv::Point2d centre = pixel(Eigen::Vector3d::Zero());
  // Each axis's ticks go along one outer edge of the box: x and y along the
  // floor edges nearest the viewer, z along a vertical edge of the back wall.
  const char* const names[] = {"x (m)", "y (m)", "z (m)"};
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Vector3d base = Eigen::Vector3d::Zero();
    if (axis == 0) {
      base.y() = view.wall_side[1] ? -0.5 : 0.5;
      base.z() = -0.5;
    } else if (axis == 1) {
      base.x() = view.wall_side[0] ? -0.5 : 0.5;
      base.z() = -0.5;
    } else {
      base.x() = view.wall_side[0] ? -0.5 : 0.5;
      base.y() = view.wall_side[1] ? 0.5 : -0.5;
    }
    const cv::Point2d middle = pixel(base);
    cv::Point2d outward = middle - centre;
    if (axis == 2) outward = cv::Point2d(middle.x < centre.x ? -1.0 : 1.0, 0.0);
    outward /= std::max(std::hypot(outward.x, outward.y), 1e-9);
    const double lo = view.bounds.min()[axis], hi = view.bounds.max()[axis];
    const double step = nice_tick_step(lo, hi, 5);
    int widest_tick = 0, baseline = 0;
    for (const double tick : nice_ticks(lo, hi, 5)) {
      Eigen::Vector3d at = base;
      at[axis] = (tick - lo) / (hi - lo) - 0.5;
      const cv::Point2d p = pixel(at);
      const std::string text = format_tick(tick, step);
      widest_tick = std::max(
          widest_tick, cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.42, 1, &baseline).width);
      cv::line(image, p, p + outward * 5.0, cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
      centred_text(image, text, p + outward * (axis == 2 ? 26.0 : 20.0), 0.42);
    }
    // The vertical axis's name sits beside its tick labels, clear of the widest of them.
    const int name_width =
        cv::getTextSize(names[axis], cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &baseline).width;
    const double name_offset = axis == 2 ? 26.0 + widest_tick / 2.0 + 10.0 + name_width / 2.0 : 58.0;
    centred_text(image, names[axis], middle + outward * name_offset, 0.5, 1, {0, 0, 0});
  }
  if (!panel.title.empty())
    centred_text(image, panel.title,
                 cv::Point2d(view.origin_x_px + view.width_px / 2.0,
                             view.origin_y_px - kTitleHeightPx / 2.0),
                 0.7, 2, {0, 0, 0});
}

// Entries in as many centred lines as the width needs.
std::vector<std::vector<int>> legend_lines(const std::vector<int>& widths, int image_width_px) {
  std::vector<std::vector<int>> lines(1);
  int used = 0;
  for (int i = 0; i < static_cast<int>(widths.size()); ++i) {
    if (!lines.back().empty() && used + widths[i] > image_width_px - 16) {
      lines.emplace_back();
      used = 0;
    }
    lines.back().push_back(i);
    used += widths[i];
  }
  return lines;
}

struct LegendEntry {
  Rgb colour;
  const char* label;
  bool box;
};

constexpr LegendEntry kLegend[] = {
    {kCorrectColour, "correct grasp point", false}, {kIncorrectColour, "incorrect", false},
    {kProjectionXyColour, "XY projection", false},  {kProjectionXzColour, "XZ projection", false},
    {kProjectionYzColour, "YZ projection", false},  {kTargetRegionColour, "target region", true}};

std::vector<int> legend_widths() {
  std::vector<int> widths;
  for (const auto& entry : kLegend) {
    int baseline = 0;
    widths.push_back(
        cv::getTextSize(entry.label, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &baseline).width + 44);
  }
  return widths;
}

int legend_height_px(int image_width_px) {
  return kLegendHeightPx +
         26 * (static_cast<int>(legend_lines(legend_widths(), image_width_px).size()) - 1);
}

void draw_legend(cv::Mat& image, int top_px) {
  const std::vector<int> widths = legend_widths();
  const auto lines = legend_lines(widths, image.cols);
  for (std::size_t line = 0; line < lines.size(); ++line) {
    int total = 0;
    for (const int i : lines[line]) total += widths[i];
    int x = std::max((image.cols - total) / 2, 8);
    const int y = top_px + kLegendHeightPx / 2 + 26 * static_cast<int>(line);
    for (const int i : lines[line]) {
      const LegendEntry& entry = kLegend[i];
      if (entry.box)
        cv::rectangle(image, cv::Point(x + 6, y - 7), cv::Point(x + 20, y + 7),
                      scalar(entry.colour), 2, cv::LINE_AA);
      else
        cv::circle(image, cv::Point(x + 13, y), 6, scalar(entry.colour), cv::FILLED, cv::LINE_AA);
      cv::putText(image, entry.label, cv::Point(x + 26, y + 6), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
      x += widths[i];
    }
  }
}

}  // namespace

Eigen::Vector3d GraspPanelView::normalised(const Eigen::Vector3d& world_m) const {
  return (world_m - bounds.min()).cwiseQuotient(bounds.sizes()) - Eigen::Vector3d::Constant(0.5);
}

Eigen::Vector2d GraspPanelView::pixel(const Eigen::Vector3d& world_m) const {
  const auto p =
      project_to_pixel(view_projection, width_px, height_px, normalised(world_m).cast<float>());
  return Eigen::Vector2d(p->x() + origin_x_px, p->y() + origin_y_px);
}

Image plot_grasp_scatter(const std::vector<GraspPanel>& panels, const GraspFigureOptions& options,
                         std::vector<GraspPanelView>* views) {
  if (panels.empty()) throw InputError("grasp scatter: no panels to draw");
  if (options.panel_width_px < 200 || options.panel_height_px < 200)
    throw InputError(
        "grasp scatter: panel size " + std::to_string(options.panel_width_px) + "x" +
        std::to_string(options.panel_height_px) + ": expected at least 200x200");
  const Eigen::AlignedBox3d bounds = options.bounds ? *options.bounds : default_bounds(panels);
  if ((bounds.sizes().array() <= 0.0).any())
    throw InputError("grasp scatter: the axis ranges must have positive extent");
  const int columns = std::clamp(options.columns, 1, static_cast<int>(panels.size()));
  const int rows = (static_cast<int>(panels.size()) + columns - 1) / columns;
  const int plot_h = options.panel_height_px - kTitleHeightPx;
  cv::Mat figure(
      rows * options.panel_height_px + legend_height_px(columns * options.panel_width_px),
      columns * options.panel_width_px, CV_8UC3, cv::Scalar(255, 255, 255));

  GlContext::for_this_thread();
  const GLuint program = detail::compile_program(kVertex, kFragment, "grasp scatter");
  GlBatch batch;
  Framebuffer framebuffer(options.panel_width_px, plot_h, options.samples);
  if (views) views->clear();
  for (std::size_t i = 0; i < panels.size(); ++i) {
    GraspPanelView view = make_view(bounds, options, options.panel_width_px, plot_h);
    view.origin_x_px = static_cast<int>(i % columns) * options.panel_width_px;
    view.origin_y_px = static_cast<int>(i / columns) * options.panel_height_px + kTitleHeightPx;
    framebuffer.bind();
    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    draw_panel_gl(panels[i], view, options, program, batch);
    const Image plot = framebuffer.read_rgb();
    const cv::Mat plot_mat(plot.height, plot.width, CV_8UC3,
                           const_cast<std::uint8_t*>(plot.rgb.data()));
    plot_mat.copyTo(figure(cv::Rect(view.origin_x_px, view.origin_y_px, plot.width, plot.height)));
    draw_panel_text(figure, panels[i], view);
    if (views) views->push_back(view);
  }
  glDeleteProgram(program);
  draw_legend(figure, rows * options.panel_height_px);

  Image image(figure.cols, figure.rows);
  for (int y = 0; y < figure.rows; ++y)
    std::copy_n(figure.ptr<std::uint8_t>(y), figure.cols * 3,
                image.rgb.begin() + static_cast<std::ptrdiff_t>(y) * figure.cols * 3);
  return image;
}

}  // namespace fragaria::render
