#pragma once
// The cockpit head-up display, drawn from the piloted aircraft's Euler angles and air data.
//
// Scales. Every HUD length is in HUD units of height/480 pixels, so a 640x480 frame has
// 1 px units. The pitch ladder is conformal with the cockpit camera (vertical field of view
// vfov): the line for elevation e is drawn focal_px * tan(pitch - e) below the screen centre
// along the rolled vertical, focal_px = (height / 2) / tan(vfov / 2), so the HUD horizon lies
// on the scene's real horizon. Near the centre that is focal_px * pi / 180 pixels per degree:
// 7.255 px/deg at 480 lines and 60 deg, and pitch +10 deg puts the horizon 415.69 * tan(10 deg)
// = 73.30 px below the centre. Roll phi rotates the ladder by phi counterclockwise as seen
// (right wing down lifts the horizon's right end); roll 90 deg stands it vertical.
// The heading tape is linear, kHeadingPxPerDeg HUD units per degree, headings increasing to
// the right: at heading 355 the 000 label sits 5 * kHeadingPxPerDeg units right of the pointer.
// Airspeed is shown in knots and altitude in feet, as on real HUDs.

#include "render/overlay.hpp"
#include "render/snapshot.hpp"

namespace disnode::render {

// Heading tape scale, HUD units per degree.
inline constexpr double kHeadingPxPerDeg = 6.0;
// Airspeed tape scale, HUD units per knot.
inline constexpr double kAirspeedPxPerKt = 3.0;
// Altitude tape scale, HUD units per foot.
inline constexpr double kAltitudePxPerFt = 0.3;
// Font size at 480 lines, pixels (scaled with the frame, never below kHudMinFontPx).
inline constexpr int kHudFontPxAt480 = 16;
inline constexpr int kHudMinFontPx = 8;
// The HUD's font: DejaVu Sans Mono Bold.
inline const std::filesystem::path& kHudFont = kMonoBoldFont;

// The scales of a HUD in a frame of a given size.
struct HudScale {
  int width = 0, height = 0;
  double unit_px = 1;   // one HUD unit: height / 480
  double focal_px = 0;  // (height / 2) / tan(vfov / 2)
  int font_px = kHudFontPxAt480;
  double heading_label_baseline_px = 0;  // rows from the top to the heading labels' baseline

  // Pixels below the centre, along the rolled vertical, of the ladder line for elevation
  // elevation_rad when the nose is at pitch_rad.
  double ladder_offset_px(double pitch_rad, double elevation_rad) const;

  // Pixels right of the pointer of the heading-tape tick for heading tick_rad.
  double heading_offset_px(double heading_rad, double tick_rad) const;
};

// The scales for a width x height frame whose cockpit camera has vertical field of view
// vfov_deg.
HudScale hud_scale(int width, int height, double vfov_deg);

// The HUD's colour and its shadow's, RGBA in 0..1.
Colour hud_colour();
Colour hud_shadow_colour();

// Builds the HUD into batch (which is cleared first), in screen pixels: pitch ladder and
// horizon (clipped to the central field), waterline mark, heading tape with pointer and
// readout, airspeed and altitude tapes with boxed readouts, load factor; under the altitude
// tape the weapons carried and the damage, if any. batch's atlas must be the HUD font at
// scale.font_px. Non-finite values read 0; tapes stop at +-1e6; negative stores read 0.
void build_hud(const HudValues& hud, const HudScale& scale, OverlayBatch& batch);

}  // namespace disnode::render
