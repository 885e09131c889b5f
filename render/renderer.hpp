#pragma once
// Draws a WorldSnapshot offscreen and reads the frame back: sky, ground, airfield, aircraft and
// missiles (instanced, one draw per shape), trails and tracers, smoke plumes and explosions,
// and the HUD (cockpit) or labels (map).
//
//   render::Renderer renderer({.width = 640, .height = 480});
//   const render::Image& frame = renderer.render(snapshot);
//   render::write_png("frame_000001.png", frame);
//
// One Renderer owns one GL context; use it from one thread at a time (render() makes the
// context current on the calling thread). Destroy it before main() returns: Mesa tears its
// state down in exit handlers, and a context destroyed after them (a static Renderer) crashes.

#include <filesystem>
#include <memory>

#include "render/camera.hpp"
#include "render/context.hpp"
#include "render/font.hpp"
#include "render/hud.hpp"
#include "render/image.hpp"
#include "render/snapshot.hpp"

namespace disnode::render {

// What to draw and how big.
struct RenderSettings {
  int width = 640, height = 480;
  int msaa_samples = 4;             // multisampling; 0 or 1 switches it off
  bool hud = true;                  // the HUD in the cockpit view
  double far_detail_below_px = 16;  // aircraft drawn shorter than this use the far mesh
  CameraSettings camera = {};
  std::filesystem::path hud_font = kHudFont;          // also the map labels
  std::filesystem::path runway_font = kSansBoldFont;  // runway designators
};

// The renderer: GL resources built once, one frame per render().
class Renderer {
 public:
  // Creates an OSMesa context of the settings' size; throws Error when a size is below 1 or
  // beyond the context's limit, or a font is missing.
  explicit Renderer(const RenderSettings& settings);

  // Draws into context, which must have the settings' size (another backend, or a test's).
  Renderer(const RenderSettings& settings, std::unique_ptr<Context> context);

  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws the snapshot and returns the frame, valid until the next render(). Throws Error
  // when the view needs a piloted aircraft (or any) that the snapshot does not have.
  const Image& render(const WorldSnapshot& world);

  // The settings it was made with.
  const RenderSettings& settings() const { return settings_; }

  // The HUD's scales in this renderer's frames.
  const HudScale& hud_scale() const { return hud_scale_; }

 private:
  struct Gpu;  // GL objects; keeps GL headers out of this one
  RenderSettings settings_;
  HudScale hud_scale_;
  std::unique_ptr<Context> context_;
  std::unique_ptr<Gpu> gpu_;
  Image frame_;
};

}  // namespace disnode::render
