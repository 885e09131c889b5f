#include "render/renderer.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>

#include "render/error.hpp"
#include "render/gl.hpp"
#include "render/map.hpp"
#include "render/mesh.hpp"
#include "render/overlay.hpp"
#include "render/scene.hpp"
#include "render/shaders.hpp"

namespace disnode::render {

namespace {

using Eigen::Vector2f;
using Eigen::Vector3d;
using Eigen::Vector3f;

constexpr std::array<Shape, 5> kShapes = {Shape::small_jet, Shape::light_propeller,
                                          Shape::large_jet, Shape::generic, Shape::missile};
constexpr float kFogPerM = 1.0f / 16000.0f;  // e-folding distance of the haze
constexpr double kGroundHalf_m = 60000;      // the ground square around the camera
constexpr float kMapSymbolPx = 28;           // aircraft length on the map, HUD units
constexpr float kMapFieldContrast = 0.35f;   // fields muted under the map's symbols
constexpr float kTrailAlphaOld = 0.15f, kTrailAlphaNew = 0.85f;
constexpr int kNumbersFontPx = 64;  // runway designators
constexpr float kSkyMarginPx = 2;   // the sky pass reaches this far below the horizon
const Colour kCaptionColour(0.95f, 0.95f, 0.95f, 1.0f);  // captions, the map's bar and arrow

// a destroyed entity's paint is darkened by this factor
constexpr float kDestroyedPaint = 0.35f;

// the least sizes below, in HUD units, are never fewer pixels than this
constexpr double kMinSizePx = 2;

// missiles: a few centimetres across a pixel at a kilometre, drawn at least this long (the far
// mesh scaled up, with a line along it), and on the map half an aircraft symbol long; HUD units
constexpr double kMissileMinUnits = 8;
constexpr float kMapMissileSymbolPx = 14;

// tracers: bright yellow, stretched (about their head) to at least this long, HUD units, so
// that a round seen nearly end-on or on the map still shows
const Vector3f kTracerColour(1.0f, 0.92f, 0.30f);
constexpr float kTracerMinUnits = 4;

// explosions: a fireball from 0.3 of its radius to all of it, yellow turning red, fading out by
// kExplosionLifetime_s; never smaller than this radius, HUD units
const Vector3f kFireballYoung(1.0f, 0.72f, 0.18f), kFireballOld(0.78f, 0.26f, 0.06f);
constexpr double kExplosionMinRadiusUnits = 4;

// plumes: puffs behind a smoking or flaming entity, in its drawn lengths (so the map's
// symbols keep theirs): from its tail back along its trail, growing and fading; a flaming
// one's first puffs are fire, turning to smoke
constexpr int kPlumePuffs = 12, kFlamePuffs = 4;
constexpr double kPlumeStart_lengths = 0.5, kPuffSpacing_lengths = 0.25;
constexpr double kPuffRadiusFirst_lengths = 0.12, kPuffRadiusLast_lengths = 0.35;
constexpr float kSmokeAlpha = 0.6f, kFlameAlpha = 0.9f, kFlameGlow = 0.7f;
const Vector3f kSmokeColour(0.42f, 0.42f, 0.44f), kFlameColour(1.0f, 0.50f, 0.10f);

// the simulated time as the views show it: "t 20.0 s", and "t 20.0 s  FROZEN" while the
// exercise is frozen
std::string time_text(const WorldSnapshot& world) {
  char text[32];
  std::snprintf(text, sizeof text, "t %.1f s", world.time_s);
  return world.frozen ? std::string(text) + "  FROZEN" : text;
}

// per-instance data of the aircraft shader
struct Instance {
  float attitude[4];  // x, y, z, w
  float offset[3];
  float paint_scale[4];
};

// a camera-facing disc
struct Sprite {
  Vector3f offset;         // centre minus camera, NED
  Eigen::Vector4f colour;  // rgb, alpha at the centre
  float radius_m, glow;
};

// one corner of a sprite as the sprite shader reads it: a sprite is two triangles of these
// (llvmpipe runs its vertex pipeline once per instance, which would cost more than the six
// vertices)
struct SpriteVertex {
  float offset[3];
  float corner[2];  // -1 or 1, x right and y up on the screen
  float colour[4];
  float radius_m, glow;
};

// what every pass of one frame needs
struct Frame {
  const WorldSnapshot& world;
  CameraPose pose;
  int width, height;
  double aspect;
  Eigen::Matrix3f view;
  Eigen::Matrix4f projection, view_projection;
  Vector3f eye;
  float fog_per_m;
  double metres_per_px;  // orthographic only
  bool cockpit;
};

// the sun: from the south-east, 50 deg up
Vector3f sun_direction() {
  const double az = 135.0 * std::numbers::pi / 180.0, el = 50.0 * std::numbers::pi / 180.0;
  return Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el))
      .cast<float>();
}

// the paint an entity is drawn in: its force's, darkened once it is destroyed
Vector3f paint_of(const EntitySnapshot& e) {
  return force_colour(e.force_id) * (e.damage >= 3 ? kDestroyedPaint : 1.0f);
}

Vector3f ground_far_colour() {
  return horizon_haze_colour() * 0.55f + grass_colour() * 0.45f;
}

void set(GLint location, const Vector3f& v) {
  glUniform3f(location, v.x(), v.y(), v.z());
}

// blending "over": colour by its alpha; the target's alpha accumulates coverage
void blend_over() {
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
}

// vertex attribute `index` of the bound array buffer: `components` floats at `offset` bytes into
// each record of `stride` bytes
void float_attribute(GLuint index, GLint components, GLsizei stride, std::size_t offset) {
  glEnableVertexAttribArray(index);
  glVertexAttribPointer(index, components, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offset));
}

// the vertex layout of OverlayVertex, bound to the current vertex array
void overlay_attributes() {
  const auto stride = static_cast<GLsizei>(sizeof(OverlayVertex));
  float_attribute(0, 3, stride, offsetof(OverlayVertex, x));
  float_attribute(1, 2, stride, offsetof(OverlayVertex, u));
  float_attribute(2, 4, stride, offsetof(OverlayVertex, r));
}

// an atlas as a one-channel texture, mipmapped for the runway numbers seen from afar
gl::Texture upload_atlas(const GlyphAtlas& atlas) {
  gl::Texture texture = gl::make_texture();
  glBindTexture(GL_TEXTURE_2D, texture.get());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, atlas.width(), atlas.height(), 0, GL_RED, GL_UNSIGNED_BYTE,
               atlas.coverage().data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glGenerateMipmap(GL_TEXTURE_2D);
  return texture;
}

// the matrix from screen pixels (x right, y down) to clip space
Eigen::Matrix4f pixel_matrix(int width, int height) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m(0, 0) = 2.0f / static_cast<float>(width);
  m(0, 3) = -1;
  m(1, 1) = -2.0f / static_cast<float>(height);
  m(1, 3) = 1;
  return m;
}

// The screen above the horizon, widened by margin_px below it: the square of clip units cut by
// the half-plane where the ray through a point climbs (its NED z falls), as a convex polygon
// (none when the whole view is below the horizon).
std::vector<Vector2f> sky_polygon(const Eigen::Matrix3d& camera_to_ned, Vector2f tan_half,
                                  int width, int height, float margin_px) {
  // the ray through clip point (x, y) is forward + x tan_x right - y tan_y down; its climb
  // (minus its NED z) is linear in x and y: c0 + cx x + cy y
  const float c0 = -static_cast<float>(camera_to_ned(2, 0));
  const float cx = -tan_half.x() * static_cast<float>(camera_to_ned(2, 1));
  const float cy = tan_half.y() * static_cast<float>(camera_to_ned(2, 2));
  const float per_px =
      std::hypot(2 * cx / static_cast<float>(width), 2 * cy / static_cast<float>(height));
  const auto climb = [&](const Vector2f& p) {
    return c0 + cx * p.x() + cy * p.y() + margin_px * per_px;
  };

  // Sutherland-Hodgman against the one edge
  const std::array<Vector2f, 4> square = {Vector2f(-1, -1), Vector2f(1, -1), Vector2f(1, 1),
                                          Vector2f(-1, 1)};
  std::vector<Vector2f> polygon;
  for (std::size_t i = 0; i < square.size(); ++i) {
    const Vector2f& a = square[i];
    const Vector2f& b = square[(i + 1) % square.size()];
    const float ha = climb(a), hb = climb(b);
    if (ha >= 0) polygon.push_back(a);
    if ((ha >= 0) != (hb >= 0)) polygon.push_back(a + (b - a) * (ha / (ha - hb)));
  }
  return polygon;
}

// one aircraft mesh with its instance buffer
struct ShapeBuffers {
  gl::VertexArray vao;
  gl::Buffer vertices, instances;
  GLsizei vertex_count = 0;
  std::vector<Instance> staged;

  ShapeBuffers(Shape shape, Detail detail) {
    const Mesh mesh = make_aircraft_mesh(shape, detail);
    vertex_count = static_cast<GLsizei>(mesh.vertices.size());
    vao = gl::make_vertex_array();
    vertices = gl::make_buffer();
    instances = gl::make_buffer();
    glBindVertexArray(vao.get());

    // per vertex
    glBindBuffer(GL_ARRAY_BUFFER, vertices.get());
    glBufferData(GL_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(MeshVertex)),
                 mesh.vertices.data(), GL_STATIC_DRAW);
    const auto stride = static_cast<GLsizei>(sizeof(MeshVertex));
    float_attribute(0, 3, stride, offsetof(MeshVertex, position_body_m));
    float_attribute(1, 3, stride, offsetof(MeshVertex, normal_body));
    float_attribute(2, 1, stride, offsetof(MeshVertex, paint));

    // per instance (divisor 1)
    glBindBuffer(GL_ARRAY_BUFFER, instances.get());
    const auto istride = static_cast<GLsizei>(sizeof(Instance));
    float_attribute(3, 4, istride, offsetof(Instance, attitude));
    float_attribute(4, 3, istride, offsetof(Instance, offset));
    float_attribute(5, 4, istride, offsetof(Instance, paint_scale));
    for (GLuint a = 3; a <= 5; ++a) glVertexAttribDivisor(a, 1);
    glBindVertexArray(0);
  }
};

// a vertex array of SpriteVertex over its own buffer
struct SpriteBuffers {
  gl::VertexArray vao = gl::make_vertex_array();
  gl::Buffer vbo = gl::make_buffer();

  SpriteBuffers() {
    glBindVertexArray(vao.get());
    glBindBuffer(GL_ARRAY_BUFFER, vbo.get());
    const auto stride = static_cast<GLsizei>(sizeof(SpriteVertex));
    float_attribute(0, 3, stride, offsetof(SpriteVertex, offset));
    float_attribute(1, 2, stride, offsetof(SpriteVertex, corner));
    float_attribute(2, 4, stride, offsetof(SpriteVertex, colour));
    float_attribute(3, 2, stride, offsetof(SpriteVertex, radius_m));
    glBindVertexArray(0);
  }
};

// a vertex array of OverlayVertex over its own buffer
struct OverlayBuffers {
  gl::VertexArray vao = gl::make_vertex_array();
  gl::Buffer vbo = gl::make_buffer();

  OverlayBuffers() {
    glBindVertexArray(vao.get());
    glBindBuffer(GL_ARRAY_BUFFER, vbo.get());
    overlay_attributes();
    glBindVertexArray(0);
  }

  // replaces the contents
  void upload(const std::vector<OverlayVertex>& vertices, GLenum usage) {
    glBindBuffer(GL_ARRAY_BUFFER, vbo.get());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(OverlayVertex)),
                 vertices.data(), usage);
  }
};

}  // namespace

// every GL object the renderer owns, and the passes that use them
struct Renderer::Gpu {
  const RenderSettings& settings;
  const HudScale& hud_scale;
  GlyphAtlas hud_atlas, numbers_atlas;
  gl::Program sky, ground, mesh, overlay, trail, sprite;
  gl::VertexArray empty_vao = gl::make_vertex_array();  // for shaders that make their vertices
  std::vector<ShapeBuffers> shapes;  // shape k: full mesh at 2k, far mesh at 2k + 1
  OverlayBuffers airfield_buffers, trail_buffers, screen_buffers;
  SpriteBuffers sprite_buffers;
  gl::VertexArray sky_vao = gl::make_vertex_array();
  gl::Buffer sky_vbo = gl::make_buffer();
  GLsizei airfield_count = 0;
  gl::Texture hud_texture, numbers_texture;
  OverlayBatch screen_batch;
  std::vector<OverlayVertex> trail_vertices;
  std::vector<Sprite> sprites;
  std::vector<SpriteVertex> sprite_vertices;
  gl::Framebuffer msaa_fbo;  // 0 (the context's own) without multisampling
  gl::Renderbuffer msaa_colour, msaa_depth;

  Gpu(const RenderSettings& s, const HudScale& scale)
      : settings(s),
        hud_scale(scale),
        hud_atlas(s.hud_font, scale.font_px),
        numbers_atlas(s.runway_font, kNumbersFontPx),
        sky(gl::make_program("sky", shaders::kSkyVertex, shaders::kSkyFragment)),
        ground(gl::make_program("ground", shaders::kGroundVertex, shaders::kGroundFragment)),
        mesh(gl::make_program("mesh", shaders::kMeshVertex, shaders::kMeshFragment)),
        overlay(gl::make_program("overlay", shaders::kOverlayVertex, shaders::kOverlayFragment)),
        trail(gl::make_program("trail", shaders::kTrailVertex, shaders::kTrailFragment)),
        sprite(gl::make_program("sprite", shaders::kSpriteVertex, shaders::kSpriteFragment)),
        hud_texture(upload_atlas(hud_atlas)),
        numbers_texture(upload_atlas(numbers_atlas)),
        screen_batch(hud_atlas) {
    for (const Shape shape : kShapes) {
      shapes.emplace_back(shape, Detail::full);
      shapes.emplace_back(shape, Detail::far);
    }

    // the airfield, built once
    OverlayBatch batch(numbers_atlas);
    build_airfield(batch);
    airfield_buffers.upload(batch.vertices(), GL_STATIC_DRAW);
    airfield_count = static_cast<GLsizei>(batch.vertices().size());

    glBindVertexArray(sky_vao.get());
    glBindBuffer(GL_ARRAY_BUFFER, sky_vbo.get());
    float_attribute(0, 2, sizeof(Vector2f), 0);
    glBindVertexArray(0);

    if (s.msaa_samples > 1) make_msaa_target();
    const GLenum error = glGetError();
    if (error != GL_NO_ERROR) {
      throw Error("OpenGL error " + std::to_string(error) + " while setting up the renderer");
    }
  }

  // the multisampled target, resolved into the context's framebuffer each frame
  void make_msaa_target() {
    GLint max_samples = 1;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    const GLsizei samples = std::min<GLsizei>(settings.msaa_samples, max_samples);
    msaa_fbo = gl::make_framebuffer();
    msaa_colour = gl::make_renderbuffer();
    msaa_depth = gl::make_renderbuffer();
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_colour.get());
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, settings.width,
                                     settings.height);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth.get());
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, settings.width,
                                     settings.height);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo.get());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              msaa_colour.get());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                              msaa_depth.get());
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw Error("the multisampled framebuffer is incomplete (msaa_samples " +
                  std::to_string(settings.msaa_samples) + ")");
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }

  // the length of an aircraft symbol on the map, pixels
  double map_symbol_px() const { return kMapSymbolPx * hud_scale.unit_px; }

  // the perspective views' focal length, pixels
  static double focal_px(const Frame& f) {
    return 0.5 * f.height / std::tan(0.5 * f.pose.vfov_rad);
  }

  // the metres a pixel spans at offset_m from the camera: the map's everywhere, else by the
  // depth along the view (0 behind the camera)
  static double metres_per_px(const Frame& f, const Vector3d& offset_m) {
    if (f.pose.orthographic) return f.metres_per_px;
    return std::max(f.pose.camera_to_ned.col(0).dot(offset_m), 0.0) / focal_px(f);
  }

  // the length on screen, pixels, of the segment between two points (0 unless both are in front
  // of the camera)
  static double screen_length_px(const Frame& f, const Vector3d& a_ned_m, const Vector3d& b_ned_m) {
    const Eigen::Vector4f a =
        f.view_projection * (a_ned_m - f.pose.position_ned_m).cast<float>().homogeneous();
    const Eigen::Vector4f b =
        f.view_projection * (b_ned_m - f.pose.position_ned_m).cast<float>().homogeneous();
    if (a.w() <= 0 || b.w() <= 0) return 0;
    const Vector2f d = a.head<2>() / a.w() - b.head<2>() / b.w();  // clip units: 2 a frame
    return 0.5 *
           std::hypot(static_cast<double>(d.x()) * f.width, static_cast<double>(d.y()) * f.height);
  }

  // a length in HUD units as pixels, never below kMinSizePx
  double units_px(double units) const { return std::max(kMinSizePx, units * hud_scale.unit_px); }

  // how many times its true size an entity is drawn: 1, but on the map a symbol's set length,
  // and a missile at least kMissileMinUnits long
  double draw_scale(const Frame& f, const EntitySnapshot& e) const {
    const double length_m = shape_dimensions(e.shape).length_m;
    const bool missile = e.shape == Shape::missile;
    if (f.pose.orthographic) {
      const double symbol_px = missile ? kMapMissileSymbolPx * hud_scale.unit_px : map_symbol_px();
      return std::max(1.0, symbol_px * f.metres_per_px / length_m);
    }
    if (!missile) return 1.0;
    const Vector3d offset = e.position_ned_m - f.pose.position_ned_m;
    return std::max(1.0, units_px(kMissileMinUnits) * metres_per_px(f, offset) / length_m);
  }

  // target, viewport, cleared to the far ground colour
  void begin(const Frame& f) {
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo.get());
    glViewport(0, 0, f.width, f.height);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_CULL_FACE);
    const Vector3f far = ground_far_colour();
    glClearColor(far.x(), far.y(), far.z(), 1);
    glClearDepth(1);
    glDepthMask(GL_TRUE);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }

  // the sky: every pixel's ray coloured by its elevation, ground haze below the horizon; drawn
  // only down to a few pixels under the horizon, as the clear colour is that haze
  void draw_sky(const Frame& f) {
    const float tan_half = static_cast<float>(std::tan(0.5 * f.pose.vfov_rad));
    const Vector2f tan_xy(tan_half * static_cast<float>(f.aspect), tan_half);
    const std::vector<Vector2f> polygon =
        sky_polygon(f.pose.camera_to_ned, tan_xy, f.width, f.height, kSkyMarginPx);
    if (polygon.empty()) return;
    glBindVertexArray(sky_vao.get());
    glBindBuffer(GL_ARRAY_BUFFER, sky_vbo.get());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(polygon.size() * sizeof(Vector2f)),
                 polygon.data(), GL_STREAM_DRAW);

    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glUseProgram(sky.get());
    set(gl::uniform(sky, "u_forward"), f.pose.camera_to_ned.col(0).cast<float>());
    set(gl::uniform(sky, "u_right"), f.pose.camera_to_ned.col(1).cast<float>());
    set(gl::uniform(sky, "u_down"), f.pose.camera_to_ned.col(2).cast<float>());
    glUniform2f(gl::uniform(sky, "u_tan_half"), tan_xy.x(), tan_xy.y());
    set(gl::uniform(sky, "u_zenith"), sky_zenith_colour());
    set(gl::uniform(sky, "u_haze"), horizon_haze_colour());
    set(gl::uniform(sky, "u_ground_far"), ground_far_colour());
    glDrawArrays(GL_TRIANGLE_FAN, 0, static_cast<GLsizei>(polygon.size()));
  }

  // the ground square around the camera; it and the airfield paint (painter's order on the
  // plane) leave the depth buffer clear, as everything drawn later is above them
  void draw_ground(const Frame& f) {
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glUseProgram(ground.get());
    set(gl::uniform(ground, "u_eye"), f.eye);
    glUniform1f(gl::uniform(ground, "u_half"),
                static_cast<float>(std::max(kGroundHalf_m, 2 * f.pose.half_height_m * f.aspect)));
    glUniformMatrix3fv(gl::uniform(ground, "u_view"), 1, GL_FALSE, f.view.data());
    glUniformMatrix4fv(gl::uniform(ground, "u_projection"), 1, GL_FALSE, f.projection.data());
    set(gl::uniform(ground, "u_grass"), grass_colour());
    set(gl::uniform(ground, "u_fog_colour"), ground_far_colour());
    glUniform1f(gl::uniform(ground, "u_fog_per_m"), f.fog_per_m);
    glUniform1f(gl::uniform(ground, "u_grid_m"), static_cast<float>(kGridSpacing_m));
    glUniform1f(gl::uniform(ground, "u_field_contrast"),
                f.pose.orthographic ? kMapFieldContrast : 1.0f);
    glBindVertexArray(empty_vao.get());
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  }

  // the airfield's paint in NED metres, blended and fogged
  void draw_airfield(const Frame& f) {
    blend_over();
    glUseProgram(overlay.get());
    glUniform1i(gl::uniform(overlay, "u_atlas"), 0);
    glUniformMatrix4fv(gl::uniform(overlay, "u_matrix"), 1, GL_FALSE, f.view_projection.data());
    set(gl::uniform(overlay, "u_origin"), f.eye);
    glUniform2f(gl::uniform(overlay, "u_shadow_offset"), 0, 0);
    glUniform4f(gl::uniform(overlay, "u_override"), 0, 0, 0, 0);
    set(gl::uniform(overlay, "u_fog_colour"), ground_far_colour());
    glUniform1f(gl::uniform(overlay, "u_fog_per_m"), f.fog_per_m);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, numbers_texture.get());
    glBindVertexArray(airfield_buffers.vao.get());
    glDrawArrays(GL_TRIANGLES, 0, airfield_count);
  }

  // aircraft and missiles in view, one instanced draw per shape and detail; the cockpit hides
  // its own; a destroyed one is darkened
  void draw_aircraft(const Frame& f) {
    const double focal = focal_px(f);
    for (ShapeBuffers& b : shapes) b.staged.clear();
    for (const EntitySnapshot& e : f.world.entities) {
      if (f.cockpit && f.world.camera.piloted_id == e.id) continue;
      const ShapeDimensions dims = shape_dimensions(e.shape);
      const double scale = draw_scale(f, e);
      const double radius_m = scale * dims.bounding_radius_m();
      if (!sphere_visible(f.pose, f.aspect, e.position_ned_m, radius_m)) continue;

      // the far mesh where the aircraft is only a few pixels long
      const Vector3d offset = e.position_ned_m - f.pose.position_ned_m;
      const double along_m = f.pose.camera_to_ned.col(0).dot(offset);
      const bool far =
          !f.pose.orthographic && focal * dims.length_m < settings.far_detail_below_px * along_m;
      const Eigen::Quaternionf q = e.attitude_body_to_ned.normalized().cast<float>();
      const Vector3f paint = paint_of(e);
      const Vector3f o = offset.cast<float>();
      shapes[2 * static_cast<std::size_t>(e.shape) + (far ? 1 : 0)].staged.push_back(
          {{q.x(), q.y(), q.z(), q.w()},
           {o.x(), o.y(), o.z()},
           {paint.x(), paint.y(), paint.z(), static_cast<float>(scale)}});
    }

    // the meshes are closed and wound counter-clockwise seen from outside: the faces turned
    // away are hidden, and culling them halves the triangles llvmpipe rasterises
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_BLEND);
    glEnable(GL_CULL_FACE);
    glUseProgram(mesh.get());
    glUniformMatrix3fv(gl::uniform(mesh, "u_view"), 1, GL_FALSE, f.view.data());
    glUniformMatrix4fv(gl::uniform(mesh, "u_projection"), 1, GL_FALSE, f.projection.data());
    set(gl::uniform(mesh, "u_trim"), trim_colour());
    set(gl::uniform(mesh, "u_sun"), sun_direction());
    set(gl::uniform(mesh, "u_fog_colour"), ground_far_colour());
    glUniform1f(gl::uniform(mesh, "u_fog_per_m"), f.fog_per_m);
    for (ShapeBuffers& b : shapes) {
      if (b.staged.empty()) continue;
      glBindVertexArray(b.vao.get());
      glBindBuffer(GL_ARRAY_BUFFER, b.instances.get());
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(b.staged.size() * sizeof(Instance)),
                   b.staged.data(), GL_STREAM_DRAW);
      glDrawArraysInstanced(GL_TRIANGLES, 0, b.vertex_count, static_cast<GLsizei>(b.staged.size()));
    }
    glDisable(GL_CULL_FACE);
  }

  // trails, line segments through the past positions to the aircraft, fading with age; a line
  // along each missile drawn enlarged, so that a few pixels of it read as a streak in its force
  // colour; and tracers, one bright segment a round; all in one draw
  void draw_trails(const Frame& f) {
    trail_vertices.clear();
    for (const EntitySnapshot& e : f.world.entities) {
      const std::size_t n = e.trail_ned_m.size();
      if (n == 0) continue;
      const Vector3f c = 0.5f * force_colour(e.force_id) + Vector3f::Constant(0.5f);
      for (std::size_t i = 0; i < n; ++i) {
        for (const std::size_t j : {i, i + 1}) {
          const Vector3f p = (j < n ? e.trail_ned_m[j] : e.position_ned_m).cast<float>();
          const float age = static_cast<float>(j) / static_cast<float>(n);
          const float alpha = kTrailAlphaOld + (kTrailAlphaNew - kTrailAlphaOld) * age;
          trail_vertices.push_back(
              {p.x(), p.y(), p.z(), 0, 0, c.x(), c.y(), c.z(), alpha});  // no uv
        }
      }
    }

    // a missile drawn enlarged: a line nose to tail in its paint
    for (const EntitySnapshot& e : f.world.entities) {
      if (e.shape != Shape::missile || (f.cockpit && f.world.camera.piloted_id == e.id)) continue;
      const double scale = draw_scale(f, e);
      if (!(scale > 1)) continue;
      const Vector3d half = e.attitude_body_to_ned.normalized() *
                            Vector3d(0.5 * scale * shape_dimensions(e.shape).length_m, 0, 0);
      const Vector3f c = paint_of(e);
      for (const Vector3d& end :
           {Vector3d(e.position_ned_m - half), Vector3d(e.position_ned_m + half)}) {
        const Vector3f p = end.cast<float>();
        trail_vertices.push_back({p.x(), p.y(), p.z(), 0, 0, c.x(), c.y(), c.z(), 1});
      }
    }

    // a tracer drawn shorter than kTracerMinUnits (end-on, or metres long on the map) is
    // stretched back from its head to that length
    const double min_px = units_px(kTracerMinUnits);
    for (const TracerSnapshot& t : f.world.tracers) {
      if (!t.head_ned_m.allFinite() || !t.tail_ned_m.allFinite()) continue;
      Vector3d tail = t.tail_ned_m;
      const double length_px = screen_length_px(f, t.head_ned_m, tail);
      if (length_px > 0 && length_px < min_px) {
        tail = t.head_ned_m + (tail - t.head_ned_m) * (min_px / length_px);
      }
      for (const Vector3d& end : {tail, t.head_ned_m}) {
        const Vector3f p = end.cast<float>();
        trail_vertices.push_back({p.x(), p.y(), p.z(), 0, 0, kTracerColour.x(), kTracerColour.y(),
                                  kTracerColour.z(), 1});
      }
    }
    if (trail_vertices.empty()) return;
    trail_buffers.upload(trail_vertices, GL_STREAM_DRAW);
    glDepthMask(GL_FALSE);
    glLineWidth(std::max(1.0f, std::round(2 * static_cast<float>(hud_scale.unit_px))));
    blend_over();
    glUseProgram(trail.get());
    glUniformMatrix4fv(gl::uniform(trail, "u_matrix"), 1, GL_FALSE, f.view_projection.data());
    set(gl::uniform(trail, "u_origin"), f.eye);
    set(gl::uniform(trail, "u_fog_colour"), ground_far_colour());
    glUniform1f(gl::uniform(trail, "u_fog_per_m"), f.fog_per_m);
    glBindVertexArray(trail_buffers.vao.get());
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(trail_vertices.size()));
    glDepthMask(GL_TRUE);
  }

  // one sprite, centred at position_ned_m
  void stage_sprite(const Frame& f, const Vector3d& position_ned_m, const Vector3f& rgb,
                    float alpha, double radius_m, float glow) {
    sprites.push_back({(position_ned_m - f.pose.position_ned_m).cast<float>(),
                       {rgb.x(), rgb.y(), rgb.z(), alpha},
                       static_cast<float>(radius_m),
                       glow});
  }

  // the puffs of a smoking or flaming entity drawn scale times its size: from its tail back
  // along its trail (newest first), or straight behind it when it has none, as far as the trail
  // reaches
  void stage_plume(const Frame& f, const EntitySnapshot& e, double scale) {
    const double length_m = scale * shape_dimensions(e.shape).length_m;
    const std::size_t n = e.trail_ned_m.size();
    const Vector3d behind =
        e.position_ned_m -
        e.attitude_body_to_ned.normalized() *
            Vector3d((kPlumeStart_lengths + kPlumePuffs * kPuffSpacing_lengths) * length_m, 0, 0);
    const auto path = [&](std::size_t i) -> const Vector3d& {
      return i == 0 ? e.position_ned_m : n == 0 ? behind : e.trail_ned_m[n - i];
    };
    const std::size_t points = 1 + std::max<std::size_t>(n, 1);

    // walk the path's segments a to b; a_m is the path's length up to a
    std::size_t i = 0;
    Vector3d a = path(0), b = path(1);
    double a_m = 0, ab_m = (b - a).norm();
    for (int k = 0; k < kPlumePuffs; ++k) {
      const double s_m = (kPlumeStart_lengths + k * kPuffSpacing_lengths) * length_m;
      while (!(s_m < a_m + ab_m)) {  // (a non-finite point ends the walk)
        if (++i + 1 >= points) return;
        a_m += ab_m;
        a = b;
        b = path(i + 1);
        ab_m = (b - a).norm();
      }
      const Vector3d p = a + (b - a) * ((s_m - a_m) / ab_m);
      const double along = static_cast<double>(k) / (kPlumePuffs - 1);
      const double radius_m =
          length_m *
          (kPuffRadiusFirst_lengths + (kPuffRadiusLast_lengths - kPuffRadiusFirst_lengths) * along);
      if (!sphere_visible(f.pose, f.aspect, p, radius_m)) continue;

      // fire (the first puffs, flaming) turning to smoke, all fading towards the end
      const float fire =
          e.flaming ? std::max(0.0f, 1.0f - static_cast<float>(k) / kFlamePuffs) : 0.0f;
      const float fade = 1.0f - static_cast<float>(k) / kPlumePuffs;
      stage_sprite(f, p, kSmokeColour + (kFlameColour - kSmokeColour) * fire,
                   (kSmokeAlpha + (kFlameAlpha - kSmokeAlpha) * fire) * fade, radius_m,
                   kFlameGlow * fire);
    }
  }

  // a fireball while it lasts: growing fast, then slowly, from 0.3 of its radius to all of it,
  // yellow turning red, fading out; never smaller than kExplosionMinRadiusUnits
  void stage_explosion(const Frame& f, const ExplosionSnapshot& x) {
    if (!(x.age_s >= 0 && x.age_s < kExplosionLifetime_s) || !(x.radius_m > 0) ||
        !x.position_ned_m.allFinite()) {
      return;
    }
    const double t = x.age_s / kExplosionLifetime_s;
    const double min_m = units_px(kExplosionMinRadiusUnits) *
                         metres_per_px(f, x.position_ned_m - f.pose.position_ned_m);
    const double radius_m = std::max(x.radius_m * (1 - 0.7 * (1 - t) * (1 - t)), min_m);
    if (!sphere_visible(f.pose, f.aspect, x.position_ned_m, radius_m)) return;
    const float age = static_cast<float>(t);
    stage_sprite(f, x.position_ned_m, kFireballYoung + (kFireballOld - kFireballYoung) * age,
                 1 - age * age, radius_m, 1 - age);
  }

  // plumes and fireballs: camera-facing discs blended far to near over the scene, hidden
  // behind nearer aircraft; fire (glowing) after smoke, as it shines through the smoke a
  // plume trails towards the camera; the cockpit's own plume is behind it
  void draw_sprites(const Frame& f) {
    sprites.clear();
    for (const EntitySnapshot& e : f.world.entities) {
      if (!(e.smoking || e.flaming) || !e.position_ned_m.allFinite()) continue;
      if (f.cockpit && f.world.camera.piloted_id == e.id) continue;
      stage_plume(f, e, draw_scale(f, e));
    }
    for (const ExplosionSnapshot& x : f.world.explosions) stage_explosion(f, x);
    if (sprites.empty()) return;
    const Vector3f forward = f.pose.camera_to_ned.col(0).cast<float>();
    const auto order = [&forward](const Sprite& s) {
      return std::pair(s.glow > 0, -forward.dot(s.offset));
    };
    std::stable_sort(sprites.begin(), sprites.end(),
                     [&order](const Sprite& a, const Sprite& b) { return order(a) < order(b); });
    sprite_vertices.clear();
    for (const Sprite& s : sprites) {
      for (const auto& [x, y] :
           {std::pair{-1.0f, -1.0f}, std::pair{1.0f, -1.0f}, std::pair{1.0f, 1.0f},
            std::pair{-1.0f, -1.0f}, std::pair{1.0f, 1.0f}, std::pair{-1.0f, 1.0f}}) {
        sprite_vertices.push_back({{s.offset.x(), s.offset.y(), s.offset.z()},
                                   {x, y},
                                   {s.colour[0], s.colour[1], s.colour[2], s.colour[3]},
                                   s.radius_m,
                                   s.glow});
      }
    }

    glBindVertexArray(sprite_buffers.vao.get());
    glBindBuffer(GL_ARRAY_BUFFER, sprite_buffers.vbo.get());
    glBufferData(GL_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(sprite_vertices.size() * sizeof(SpriteVertex)),
                 sprite_vertices.data(), GL_STREAM_DRAW);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    blend_over();
    glUseProgram(sprite.get());
    glUniformMatrix3fv(gl::uniform(sprite, "u_view"), 1, GL_FALSE, f.view.data());
    glUniformMatrix4fv(gl::uniform(sprite, "u_projection"), 1, GL_FALSE, f.projection.data());
    set(gl::uniform(sprite, "u_fog_colour"), ground_far_colour());
    glUniform1f(gl::uniform(sprite, "u_fog_per_m"), f.fog_per_m);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(sprite_vertices.size()));
    glDepthMask(GL_TRUE);
  }

  // corner text: its gap from the frame's edges, and the baselines of a top and a bottom line
  float corner_pad() const { return std::max(12 * static_cast<float>(hud_scale.unit_px), 2.0f); }
  float descent() const {
    return static_cast<float>(hud_atlas.pixel_size() - hud_atlas.digit_height());
  }
  float top_baseline() const { return corner_pad() + static_cast<float>(hud_atlas.digit_height()); }
  float bottom_baseline(const Frame& f) const {
    return static_cast<float>(f.height) - corner_pad() - descent();
  }
  float text_width(std::string_view text) const {
    return static_cast<float>(hud_atlas.text_width(text));
  }

  // the call sign of the aircraft the chase or cockpit view is framed on and the time, in the
  // bottom-left corner
  void build_caption(const Frame& f) {
    std::string text;
    if (f.pose.subject && !f.world.entities[*f.pose.subject].label.empty()) {
      text = f.world.entities[*f.pose.subject].label + "  ";
    }
    text += time_text(f.world);
    screen_batch.text(Canvas::screen(), text, corner_pad(), bottom_baseline(f), Align::left,
                      kCaptionColour);
  }

  // the map: the time top left, a north arrow top right, a 1-2-5 scale bar bottom left (all
  // inside the frame), and each aircraft's call sign, altitude and heading beside it, nudged off
  // those and off each other
  void build_map_overlay(const Frame& f) {
    const Canvas screen = Canvas::screen();
    const float unit = static_cast<float>(hud_scale.unit_px);
    const float width = static_cast<float>(f.width), height = static_cast<float>(f.height);
    const float pad = corner_pad(), digit = static_cast<float>(hud_atlas.digit_height());
    const float line_px = static_cast<float>(hud_atlas.pixel_size()) + 2;
    const float lw = std::max(1.0f, std::round(2 * unit));
    std::vector<Eigen::AlignedBox2f> placed;  // what labels keep off

    // the time
    const std::string time = time_text(f.world);
    screen_batch.text(screen, time, pad, top_baseline(), Align::left, kCaptionColour);
    placed.emplace_back(Vector2f(0, 0),
                        Vector2f(pad + text_width(time) + 2, top_baseline() + descent() + 2));

    // the north arrow, an N under it
    const float arrow_h = std::max(20 * unit, digit), arrow_half_w = 0.35f * arrow_h;
    const float nx = width - pad - std::max(arrow_half_w, 0.5f * text_width("N"));
    const float n_baseline = pad + arrow_h + std::max(4 * unit, 1.0f) + digit;
    screen_batch.triangle(screen, {nx, pad}, {nx + arrow_half_w, pad + arrow_h},
                          {nx - arrow_half_w, pad + arrow_h}, kCaptionColour);
    screen_batch.text(screen, "N", nx, n_baseline, Align::centre, kCaptionColour);
    placed.emplace_back(Vector2f(nx - arrow_half_w - pad, 0), Vector2f(width, n_baseline + 2));

    // the scale bar: the longest 1-2-5 length within a quarter of the width that leaves its
    // label room beside it
    const float gap = std::max(6 * unit, 2.0f);
    double max_px = 0.25 * width;
    double length_m = 0;
    std::string label;
    float bar_px = 0;
    for (;;) {
      length_m = scale_bar_length_m(max_px * f.metres_per_px);
      label = scale_bar_label(length_m);
      bar_px = static_cast<float>(length_m / f.metres_per_px);
      if (pad + 1 + bar_px + gap + text_width(label) + pad <= width || bar_px < 1) break;
      max_px = 0.99 * bar_px;  // the next step down
    }
    // on the label's baseline, its line and left end on whole pixels
    const float snap = std::fmod(lw, 2.0f) * 0.5f;
    const float x0 = std::round(pad) + snap, y0 = std::round(bottom_baseline(f)) - snap;
    const float tick = std::max(0.6f * digit, 2.0f);
    screen_batch.line(screen, {x0, y0}, {x0 + bar_px, y0}, lw, kCaptionColour);
    screen_batch.line(screen, {x0, y0 - tick}, {x0, y0}, lw, kCaptionColour);
    screen_batch.line(screen, {x0 + bar_px, y0 - tick}, {x0 + bar_px, y0}, lw, kCaptionColour);
    screen_batch.text(screen, label, x0 + bar_px + gap, y0, Align::left, kCaptionColour);
    placed.emplace_back(Vector2f(0, y0 - std::max(tick, digit) - 2),
                        Vector2f(x0 + bar_px + gap + text_width(label) + 2, height));

    for (const EntitySnapshot& e : f.world.entities) {
      if (e.label.empty() || !e.position_ned_m.allFinite()) continue;
      const Eigen::Vector4f clip =
          f.view_projection *
          (e.position_ned_m - f.pose.position_ned_m).cast<float>().homogeneous();
      const float symbol_x = (clip.x() / clip.w() * 0.5f + 0.5f) * width;
      const float symbol_y = (0.5f - clip.y() / clip.w() * 0.5f) * height;

      // two lines beside the symbol, centred on it: right of it, else left of it, else a whole
      // line down or up, and so on, the first place in the frame that is free, else the one
      // that covers the least of what is placed
      const std::string detail = altitude_heading_text(e);
      const float gap_x = 0.5f * static_cast<float>(map_symbol_px()) + 4 * unit;
      const float width_px = std::max(text_width(e.label), text_width(detail));
      const float centred = symbol_y - 0.5f * (line_px - digit);
      const auto box_at = [&](float x, float baseline) {
        return Eigen::AlignedBox2f(Vector2f(x - 2, baseline - digit - 2),
                                   Vector2f(x + width_px + 2, baseline + line_px + descent() + 2));
      };
      const auto covered = [&](const Eigen::AlignedBox2f& box) {
        float area = 0;
        for (const Eigen::AlignedBox2f& other : placed) {
          if (other.intersects(box)) area += other.intersection(box).volume();
        }
        return area;
      };
      const Eigen::AlignedBox2f frame_box(Vector2f(0, 0), Vector2f(width, height));
      float x = symbol_x + gap_x, y = centred, best = std::numeric_limits<float>::infinity();
      for (int k = 0; k <= 16 && best > 0; ++k) {
        const int lines = k % 2 == 1 ? (k + 1) / 2 : -(k / 2);  // 0, 1 down, 1 up, 2 down, ...
        const float baseline = centred + static_cast<float>(lines) * line_px;
        for (const float left : {symbol_x + gap_x, symbol_x - gap_x - width_px}) {
          const Eigen::AlignedBox2f box = box_at(left, baseline);
          if (!frame_box.contains(box)) continue;
          const float area = covered(box);
          if (area < best) {
            best = area;
            x = left;
            y = baseline;
          }
          if (best == 0) break;
        }
      }
      placed.push_back(box_at(x, y));
      const Vector3f c = 0.6f * force_colour(e.force_id) + Vector3f::Constant(0.4f);
      const Colour colour(c.x(), c.y(), c.z(), 1.0f);
      screen_batch.text(screen, e.label, x, y, Align::left, colour);
      screen_batch.text(screen, detail, x, y + line_px, Align::left, colour);

      // a leader line back to the symbol from a label that had to move
      if (y != centred) {
        const float near_x = x > symbol_x ? x - 2 * unit : x + width_px + 2 * unit;
        const float mid_y = y + 0.5f * (line_px - digit);
        screen_batch.line(screen, {symbol_x, symbol_y}, {near_x, mid_y}, std::max(1.0f, unit),
                          {c.x(), c.y(), c.z(), 0.8f});
      }
    }
  }

  // the tower's caption and, under the aircraft it looks at (at the centre), its call sign and
  // range
  void build_tower_overlay(const Frame& f) {
    const Canvas screen = Canvas::screen();
    screen_batch.text(screen, "TOWER  " + time_text(f.world), corner_pad(), top_baseline(),
                      Align::left, kCaptionColour);
    if (!f.pose.subject) return;
    const EntitySnapshot& e = f.world.entities[*f.pose.subject];
    const double distance_m = (e.position_ned_m - f.pose.position_ned_m).norm();
    char range[32];
    std::snprintf(range, sizeof range, "%.1f km", distance_m / 1000.0);
    const std::string text = e.label.empty() ? range : e.label + "  " + range;

    // below the subject's bounding sphere, which the zoom keeps at least its set size
    const double radius_px =
        focal_px(f) * shape_dimensions(e.shape).bounding_radius_m() / std::max(distance_m, 1.0);
    const float baseline =
        std::min(0.5f * static_cast<float>(f.height) + static_cast<float>(radius_px) +
                     std::max(4 * static_cast<float>(hud_scale.unit_px), 1.0f) +
                     static_cast<float>(hud_atlas.digit_height()),
                 bottom_baseline(f));
    screen_batch.text(screen, text, 0.5f * static_cast<float>(f.width), baseline, Align::centre,
                      kCaptionColour);
  }

  // the screen batch in pixels, twice: the shadow one pixel down-right, then the colours
  void draw_screen_overlay(const Frame& f) {
    if (screen_batch.vertices().empty()) return;
    screen_buffers.upload(screen_batch.vertices(), GL_STREAM_DRAW);
    glDisable(GL_DEPTH_TEST);
    blend_over();
    glUseProgram(overlay.get());
    const Eigen::Matrix4f pixels = pixel_matrix(f.width, f.height);
    glUniformMatrix4fv(gl::uniform(overlay, "u_matrix"), 1, GL_FALSE, pixels.data());
    glUniform3f(gl::uniform(overlay, "u_origin"), 0, 0, 0);
    glUniform1f(gl::uniform(overlay, "u_fog_per_m"), 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, hud_texture.get());
    glBindVertexArray(screen_buffers.vao.get());

    const float shadow_px = std::max(1.0f, std::round(static_cast<float>(hud_scale.unit_px)));
    const Colour shadow = hud_shadow_colour();
    const std::vector<OverlayRange> ranges = screen_batch.ranges();
    for (const bool is_shadow : {true, false}) {
      glUniform2f(gl::uniform(overlay, "u_shadow_offset"),
                  is_shadow ? 2 * shadow_px / static_cast<float>(f.width) : 0.0f,
                  is_shadow ? -2 * shadow_px / static_cast<float>(f.height) : 0.0f);
      glUniform4f(gl::uniform(overlay, "u_override"), shadow[0], shadow[1], shadow[2],
                  is_shadow ? shadow[3] : 0.0f);
      for (const OverlayRange& range : ranges) {
        if (range.clip) {
          glEnable(GL_SCISSOR_TEST);
          glScissor(range.clip->x, f.height - range.clip->y - range.clip->height, range.clip->width,
                    range.clip->height);
        } else {
          glDisable(GL_SCISSOR_TEST);
        }
        glDrawArrays(GL_TRIANGLES, static_cast<GLint>(range.first),
                     static_cast<GLsizei>(range.count));
      }
    }
    glDisable(GL_SCISSOR_TEST);
  }

  // the samples resolved into the context's framebuffer
  void resolve(const Frame& f) {
    if (msaa_fbo.get() == 0) return;
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo.get());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, f.width, f.height, 0, 0, f.width, f.height, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }
};

Renderer::Renderer(const RenderSettings& settings)
    : Renderer(settings, make_context(settings.width, settings.height)) {}

Renderer::Renderer(const RenderSettings& settings, std::unique_ptr<Context> context)
    : settings_(settings), context_(std::move(context)) {
  assert(context_);
  if (context_->width() != settings.width || context_->height() != settings.height) {
    throw Error("the context is " + std::to_string(context_->width()) + "x" +
                std::to_string(context_->height()) + ", the settings ask for " +
                std::to_string(settings.width) + "x" + std::to_string(settings.height));
  }
  hud_scale_ = ::disnode::render::hud_scale(settings.width, settings.height,
                                            settings.camera.cockpit_vfov_deg);
  context_->make_current();
  gpu_ = std::make_unique<Gpu>(settings_, hud_scale_);
}

Renderer::~Renderer() {
  // GL objects go while their context is current
  if (context_) context_->make_current();
  gpu_.reset();
}

const Image& Renderer::render(const WorldSnapshot& world) {
  // the camera first: a bad snapshot throws before any drawing
  const int w = settings_.width, h = settings_.height;
  const double aspect = static_cast<double>(w) / h;
  const CameraPose pose = camera_pose(world, aspect, settings_.camera);
  const Eigen::Matrix3f view = view_rotation(pose);
  const Eigen::Matrix4f proj = projection(pose, aspect);
  Eigen::Matrix4f view4 = Eigen::Matrix4f::Identity();
  view4.topLeftCorner<3, 3>() = view;
  const Frame f{world,
                pose,
                w,
                h,
                aspect,
                view,
                proj,
                proj * view4,
                pose.position_ned_m.cast<float>(),
                pose.orthographic ? 0.0f : kFogPerM,
                2 * pose.half_height_m / h,
                world.camera.view == View::cockpit};
  context_->make_current();
  Gpu& g = *gpu_;

  // the world
  g.begin(f);
  if (!pose.orthographic) g.draw_sky(f);
  g.draw_ground(f);
  g.draw_airfield(f);
  g.draw_aircraft(f);
  g.draw_trails(f);
  g.draw_sprites(f);

  // the screen: the HUD in the cockpit, labels on the map, captions
  g.screen_batch.clear();
  if (f.cockpit && settings_.hud) build_hud(world.hud, hud_scale_, g.screen_batch);
  if (world.camera.view == View::cockpit || world.camera.view == View::chase) g.build_caption(f);
  if (pose.orthographic) g.build_map_overlay(f);
  if (world.camera.view == View::tower) g.build_tower_overlay(f);
  g.draw_screen_overlay(f);

  g.resolve(f);
  context_->read_pixels(frame_);
  return frame_;
}

}  // namespace disnode::render
