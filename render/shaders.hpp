#pragma once
// The renderer's GLSL 3.30 core shaders. Positions reach the GPU relative to the camera (in
// NED metres), so single precision holds centimetres tens of kilometres out.

namespace disnode::render::shaders {

// sky: the part of the screen above the horizon (a polygon in clip units); each pixel's ray
// colours itself by its elevation
inline constexpr const char* kSkyVertex = R"(#version 330 core
layout(location = 0) in vec2 a_ndc;
out vec2 v_ndc;
void main() {
  v_ndc = a_ndc;
  gl_Position = vec4(a_ndc, 0.0, 1.0);
})";

inline constexpr const char* kSkyFragment = R"(#version 330 core
in vec2 v_ndc;
uniform vec3 u_forward, u_right, u_down;  // camera axes in NED
uniform vec2 u_tan_half;                  // tan of the half fields of view, x and y
uniform vec3 u_zenith, u_haze, u_ground_far;
out vec4 colour;
void main() {
  vec3 ray = normalize(u_forward + v_ndc.x * u_tan_half.x * u_right
                                 - v_ndc.y * u_tan_half.y * u_down);
  float up = -ray.z;
  vec3 sky = mix(u_haze, u_zenith, sqrt(max(up, 0.0)));
  colour = vec4(up >= 0.0 ? sky : u_ground_far, 1.0);
})";

// ground: a square around the camera with fields and a grid, fogged with distance
inline constexpr const char* kGroundVertex = R"(#version 330 core
uniform vec3 u_eye;       // camera position, NED
uniform float u_half;     // half the square's side, metres
uniform mat3 u_view;
uniform mat4 u_projection;
out vec2 v_world;
out vec3 v_offset;
void main() {
  vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1)) * 2.0 - 1.0;
  v_offset = vec3(corner * u_half, -u_eye.z);
  v_world = u_eye.xy + corner * u_half;
  gl_Position = u_projection * vec4(u_view * v_offset, 1.0);
})";

inline constexpr const char* kGroundFragment = R"(#version 330 core
in vec2 v_world;
in vec3 v_offset;
uniform vec3 u_grass, u_fog_colour;
uniform float u_fog_per_m, u_grid_m, u_field_contrast;
out vec4 colour;
float hash(vec2 cell) { return fract(sin(dot(cell, vec2(127.1, 311.7))) * 43758.5453); }
void main() {
  // fields: 400 m squares of slightly different greens and browns
  vec2 cell = floor(v_world / 400.0);
  float h = hash(cell);
  vec3 field = u_grass * (1.0 + u_field_contrast * (0.22 * h - 0.11));
  field = mix(field, vec3(0.50, 0.47, 0.30), step(0.82, h) * 0.5 * u_field_contrast);

  // grid lines one pixel wide, faded where they would crowd
  vec2 g = v_world / u_grid_m;
  vec2 w = max(fwidth(g), vec2(1e-6));
  vec2 a = abs(fract(g - 0.5) - 0.5) / w;
  float line = (1.0 - clamp(min(a.x, a.y), 0.0, 1.0)) * (1.0 - smoothstep(0.04, 0.15, max(w.x, w.y)));
  field = mix(field, vec3(0.78, 0.82, 0.62), 0.35 * line);

  float fog = 1.0 - exp(-length(v_offset) * u_fog_per_m);
  colour = vec4(mix(field, u_fog_colour, fog), 1.0);
})";

// aircraft: one mesh, many instances (attitude, offset from the camera, paint, scale)
inline constexpr const char* kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_paint;
layout(location = 3) in vec4 i_attitude;  // body-to-NED quaternion (x, y, z, w)
layout(location = 4) in vec3 i_offset;    // CG minus camera, NED
layout(location = 5) in vec4 i_paint_scale;
uniform mat3 u_view;
uniform mat4 u_projection;
uniform vec3 u_trim;
out vec3 v_normal;
out vec3 v_colour;
out float v_distance;
vec3 rotate(vec4 q, vec3 v) {
  vec3 t = 2.0 * cross(q.xyz, v);
  return v + q.w * t + cross(q.xyz, t);
}
void main() {
  vec3 offset = i_offset + rotate(i_attitude, a_position * i_paint_scale.w);
  v_normal = rotate(i_attitude, a_normal);
  v_colour = mix(u_trim, i_paint_scale.rgb, a_paint);
  v_distance = length(offset);
  gl_Position = u_projection * vec4(u_view * offset, 1.0);
})";

inline constexpr const char* kMeshFragment = R"(#version 330 core
in vec3 v_normal;
in vec3 v_colour;
in float v_distance;
uniform vec3 u_sun;  // unit vector towards the sun, NED
uniform vec3 u_fog_colour;
uniform float u_fog_per_m;
out vec4 colour;
void main() {
  vec3 n = normalize(v_normal);  // outward: only faces turned towards the camera are drawn
  float shade = 0.42 + 0.58 * max(dot(n, u_sun), 0.0);
  float fog = 1.0 - exp(-v_distance * u_fog_per_m);
  colour = vec4(mix(v_colour * shade, u_fog_colour, fog), 1.0);
})";

// overlays: coloured triangles and lines that sample the glyph atlas (HUD, labels, runway
// paint); u_shadow_offset and u_override draw the same batch again as its shadow
inline constexpr const char* kOverlayVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_colour;
uniform mat4 u_matrix;
uniform vec3 u_origin;
uniform vec2 u_shadow_offset;  // in clip units
out vec2 v_uv;
out vec4 v_colour;
out float v_distance;
void main() {
  vec3 p = a_position - u_origin;
  v_uv = a_uv;
  v_colour = a_colour;
  v_distance = length(p);
  gl_Position = u_matrix * vec4(p, 1.0);
  gl_Position.xy += u_shadow_offset * gl_Position.w;
})";

inline constexpr const char* kOverlayFragment = R"(#version 330 core
in vec2 v_uv;
in vec4 v_colour;
in float v_distance;
uniform sampler2D u_atlas;
uniform vec4 u_override;  // used instead of the vertex colour when its alpha is above 0
uniform vec3 u_fog_colour;
uniform float u_fog_per_m;
out vec4 colour;
void main() {
  vec4 c = u_override.a > 0.0 ? u_override : v_colour;
  float fog = 1.0 - exp(-v_distance * u_fog_per_m);
  colour = vec4(mix(c.rgb, u_fog_colour, fog), c.a * texture(u_atlas, v_uv).r);
})";

// trails: lines of one colour each, fogged at their ends (a segment spans a small fraction of
// the fog's e-folding distance, so the fog is linear along it); the fragment only passes the
// colour on, which is most of a thin line's cost in llvmpipe with multisampling
inline constexpr const char* kTrailVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 2) in vec4 a_colour;
uniform mat4 u_matrix;
uniform vec3 u_origin;
uniform vec3 u_fog_colour;
uniform float u_fog_per_m;
out vec4 v_colour;
void main() {
  vec3 p = a_position - u_origin;
  float fog = 1.0 - exp(-length(p) * u_fog_per_m);
  v_colour = vec4(mix(a_colour.rgb, u_fog_colour, fog), a_colour.a);
  gl_Position = u_matrix * vec4(p, 1.0);
})";

inline constexpr const char* kTrailFragment = R"(#version 330 core
in vec4 v_colour;
out vec4 colour;
void main() {
  colour = v_colour;
})";

// sprites: camera-facing discs (fireballs, smoke puffs), each a square of two triangles whose
// corners carry the disc's centre; fogged by the distance of their centre, opaque at the
// centre and soft at the rim, whitened towards the centre by their glow (a fireball's hot core)
inline constexpr const char* kSpriteVertex = R"(#version 330 core
layout(location = 0) in vec3 a_offset;       // centre minus camera, NED
layout(location = 1) in vec2 a_corner;       // -1 or 1: x right, y up
layout(location = 2) in vec4 a_colour;       // rgb, alpha at the centre
layout(location = 3) in vec2 a_radius_glow;  // radius in metres, glow 0..1
uniform mat3 u_view;
uniform mat4 u_projection;
uniform vec3 u_fog_colour;
uniform float u_fog_per_m;
out vec2 v_corner;
out vec4 v_colour;
out float v_glow;
void main() {
  v_corner = a_corner;
  float fog = 1.0 - exp(-length(a_offset) * u_fog_per_m);
  v_colour = vec4(mix(a_colour.rgb, u_fog_colour, fog), a_colour.a);
  v_glow = a_radius_glow.y * (1.0 - fog);
  vec3 eye = u_view * a_offset;
  eye.xy += a_corner * a_radius_glow.x;  // eye space: x right, y up, facing the camera
  gl_Position = u_projection * vec4(eye, 1.0);
})";

inline constexpr const char* kSpriteFragment = R"(#version 330 core
in vec2 v_corner;
in vec4 v_colour;
in float v_glow;
out vec4 colour;
void main() {
  float r2 = dot(v_corner, v_corner);
  if (r2 >= 1.0) discard;
  vec3 core = mix(v_colour.rgb, vec3(1.0, 0.92, 0.55), v_glow * (1.0 - r2));
  colour = vec4(core, v_colour.a * (1.0 - r2 * r2));
})";

}  // namespace disnode::render::shaders
