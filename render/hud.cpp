#include "render/hud.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "dynamics/format.hpp"
#include "dynamics/units.hpp"

namespace disnode::render {

namespace {

constexpr double kMpsPerKt = 1852.0 / 3600.0;

// the central field the pitch ladder is clipped to, HUD units from the centre
constexpr double kLadderHalfWidth = 175, kLadderHalfHeight = 165;
// ladder rungs: inner gap, lengths, end ticks
constexpr double kRungGap = 40, kRungLength10 = 60, kRungLength5 = 30, kRungTick = 8;
constexpr double kHorizonLength = 400;
// heading tape: half span, rows of labels, ticks and pointer
constexpr double kHeadingHalfSpan = 165, kHeadingLabelRow = 32, kHeadingTickTop = 38,
                 kHeadingTickBottom = 46, kHeadingMinorTickTop = 42;
// airspeed and altitude tapes: distance from the centre, half length, ticks
constexpr double kTapeOffset = 210, kTapeHalfLength = 120, kTapeMajorTick = 10, kTapeMinorTick = 5,
                 kTapeLabelGap = 14;

// the weapons and damage lines: the first baseline this far below the centre, under the
// ladder's field (its horizon ends 35 units short of the altitude tape, too near for the lines
// to sit beside it), and this far inside the frame's right edge
constexpr double kStoresBaseline = kLadderHalfHeight + 20, kStoresMargin = 12;

// the largest magnitudes shown: angles (any more is meaningless) and tape values
constexpr double kMaxAngle_rad = 1e3, kMaxTape = 1e6;

// headings wrap into [0, 360)
double wrap_deg(double deg) {
  const double wrapped = std::fmod(deg, 360.0);
  return wrapped < 0 ? wrapped + 360.0 : wrapped;
}

// the signed difference a - b folded into (-180, 180]
double delta_deg(double a_deg, double b_deg) {
  double d = wrap_deg(a_deg - b_deg);
  if (d > 180.0) d -= 360.0;
  return d;
}

std::string format_int(const char* pattern, long value) {
  char text[32];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

// everything the builders share
struct Pen {
  OverlayBatch& batch;
  const HudScale& scale;
  float u;       // one HUD unit in pixels
  float line;    // line width in pixels
  float cx, cy;  // screen centre
  Colour colour;

  float px(double units) const { return static_cast<float>(units) * u; }
  // half the digit height, to centre numbers on a tick
  float half_digits() const { return 0.5f * static_cast<float>(batch.atlas().digit_height()); }
};

// horizon and rungs every 5 deg, labelled every 10 deg, rotated by roll, clipped
void add_pitch_ladder(Pen& p, const HudValues& hud) {
  const Canvas ladder = Canvas::rotated({p.cx, p.cy}, static_cast<float>(hud.roll_rad));
  const ClipRect clip{static_cast<int>(std::lround(p.cx - p.px(kLadderHalfWidth))),
                      static_cast<int>(std::lround(p.cy - p.px(kLadderHalfHeight))),
                      static_cast<int>(std::lround(2 * p.px(kLadderHalfWidth))),
                      static_cast<int>(std::lround(2 * p.px(kLadderHalfHeight)))};
  p.batch.begin_clip(clip);

  // the horizon, with a gap for the waterline mark
  const float horizon = static_cast<float>(p.scale.ladder_offset_px(hud.pitch_rad, 0.0));
  for (const float side : {-1.0f, 1.0f}) {
    p.batch.line(ladder, {side * p.px(kRungGap), horizon}, {side * p.px(kHorizonLength), horizon},
                 p.line, p.colour);
  }

  // rungs whose elevation is within the field of view (plus a margin)
  const double visible_deg =
      std::atan(p.scale.height / (2.0 * p.scale.focal_px)) / kRadPerDeg + 10.0;
  for (int e = -85; e <= 85; e += 5) {
    if (e == 0 || std::abs(e - hud.pitch_rad / kRadPerDeg) > visible_deg) continue;
    const float y = static_cast<float>(p.scale.ladder_offset_px(hud.pitch_rad, e * kRadPerDeg));
    const bool major = e % 10 == 0;
    const float inner = p.px(kRungGap);
    const float outer = inner + p.px(major ? kRungLength10 : kRungLength5);
    const float tick = p.px(kRungTick) * (e > 0 ? 1.0f : -1.0f);  // towards the horizon
    for (const float side : {-1.0f, 1.0f}) {
      // climbing rungs solid, diving rungs dashed
      if (e > 0) {
        p.batch.line(ladder, {side * inner, y}, {side * outer, y}, p.line, p.colour);
      } else {
        const float dash = (outer - inner) * 0.4f;
        p.batch.line(ladder, {side * inner, y}, {side * (inner + dash), y}, p.line, p.colour);
        p.batch.line(ladder, {side * (outer - dash), y}, {side * outer, y}, p.line, p.colour);
      }
      p.batch.line(ladder, {side * inner, y}, {side * inner, y + tick}, p.line, p.colour);
      if (major) {
        p.batch.text(ladder, std::to_string(e), side * (outer + p.px(6)), y + p.half_digits(),
                     side < 0 ? Align::right : Align::left, p.colour);
      }
    }
  }
  p.batch.end_clip();
}

// the waterline mark: where the nose points, fixed at the centre
void add_waterline(Pen& p) {
  const Canvas screen = Canvas::screen();
  const float c[][2] = {{-24, 0}, {-12, 0}, {-6, 8}, {0, 0}, {6, 8}, {12, 0}, {24, 0}};
  for (std::size_t i = 0; i + 1 < std::size(c); ++i) {
    p.batch.line(screen, {p.cx + p.px(c[i][0]), p.cy + p.px(c[i][1])},
                 {p.cx + p.px(c[i + 1][0]), p.cy + p.px(c[i + 1][1])}, p.line, p.colour);
  }
}

// the heading tape at the top: ticks every 5 deg, labels every 10 deg, pointer and readout
void add_heading_tape(Pen& p, const HudValues& hud) {
  const Canvas screen = Canvas::screen();
  const double heading_deg = wrap_deg(hud.heading_rad / kRadPerDeg);
  const double half_span_deg = kHeadingHalfSpan / kHeadingPxPerDeg;
  const float label_row = static_cast<float>(p.scale.heading_label_baseline_px);
  const float label_half = 0.5f * static_cast<float>(p.batch.atlas().text_width("000"));

  for (int tick = 0; tick < 360; tick += 5) {
    const double d = delta_deg(tick, heading_deg);
    if (std::abs(d) > half_span_deg) continue;
    const float x =
        p.cx + static_cast<float>(p.scale.heading_offset_px(hud.heading_rad, tick * kRadPerDeg));
    const bool major = tick % 10 == 0;
    p.batch.line(screen, {x, p.px(major ? kHeadingTickTop : kHeadingMinorTickTop)},
                 {x, p.px(kHeadingTickBottom)}, p.line, p.colour);
    if (major && std::abs(x - p.cx) + label_half <= p.px(kHeadingHalfSpan)) {
      p.batch.text(screen, format_int("%03ld", tick), x, label_row, Align::centre, p.colour);
    }
  }

  // the pointer under the tape, and the heading readout under it
  const float apex = p.px(kHeadingTickBottom + 3);
  p.batch.triangle(screen, {p.cx, apex}, {p.cx + p.px(6), apex + p.px(9)},
                   {p.cx - p.px(6), apex + p.px(9)}, p.colour);
  const long shown = std::lround(heading_deg) % 360;
  p.batch.text(screen, format_int("%03ld", shown), p.cx, apex + p.px(28), Align::centre, p.colour);
}

// a vertical tape: value at the centre, ticks every minor_step, labels every label_step,
// ticks and labels on side (-1 left, +1 right) of the tape line, a boxed readout
void add_tape(Pen& p, double value, double px_per_unit, int minor_step, int label_step, float side,
              const std::string& readout, const char* caption) {
  const Canvas screen = Canvas::screen();
  const float x_line = p.cx + side * p.px(kTapeOffset);
  const float half = p.px(kTapeHalfLength);
  p.batch.line(screen, {x_line, p.cy - half}, {x_line, p.cy + half}, p.line, p.colour);

  // the readout box, on the outer side of the line, pointing at it
  const float box_w = static_cast<float>(p.batch.atlas().text_width(readout)) + p.px(12);
  const float box_h = static_cast<float>(p.batch.atlas().digit_height()) + p.px(12);
  const float box_near = x_line + side * p.px(12);
  const float box_x = side < 0 ? box_near - box_w : box_near;
  p.batch.frame(screen, box_x, p.cy - 0.5f * box_h, box_w, box_h, p.line, p.colour);
  p.batch.triangle(screen, {x_line + side * p.px(3), p.cy}, {box_near, p.cy - p.px(6)},
                   {box_near, p.cy + p.px(6)}, p.colour);
  p.batch.text(screen, readout, box_x + 0.5f * box_w, p.cy + p.half_digits(), Align::centre,
               p.colour);

  // ticks and labels of the values within the tape's length, none under the box
  const double half_range = kTapeHalfLength / px_per_unit;
  const long first = static_cast<long>(std::ceil((value - half_range) / minor_step));
  const long last = static_cast<long>(std::floor((value + half_range) / minor_step));
  for (long k = first; k <= last; ++k) {
    const long tick = k * minor_step;
    const float y =
        p.cy - static_cast<float>((static_cast<double>(tick) - value) * px_per_unit * p.u);
    const bool labelled = tick % label_step == 0;
    const float length = p.px(labelled ? kTapeMajorTick : kTapeMinorTick);
    p.batch.line(screen, {x_line, y}, {x_line + side * length, y}, p.line, p.colour);
    if (labelled && std::abs(y - p.cy) > 0.5f * box_h + p.half_digits() + p.px(2)) {
      p.batch.text(screen, std::to_string(tick), x_line + side * p.px(kTapeLabelGap),
                   y + p.half_digits(), side < 0 ? Align::right : Align::left, p.colour);
    }
  }

  // the caption above the tape
  p.batch.text(screen, caption, x_line, p.cy - half - p.px(10), Align::centre, p.colour);
}

// the weapons left ("GUN 200  MSL 2", each only when carried) and any damage, lines centred
// under the altitude tape below the ladder's field, kept inside the frame
void add_stores(Pen& p, const HudValues& hud) {
  std::vector<std::string> lines;
  std::string weapons;
  if (hud.gun_rounds) weapons = format_int("GUN %ld", std::max(0L, long{*hud.gun_rounds}));
  if (hud.missiles) {
    if (!weapons.empty()) weapons += "  ";
    weapons += format_int("MSL %ld", std::max(0L, long{*hud.missiles}));
  }
  if (!weapons.empty()) lines.push_back(weapons);
  if (hud.damage > 0) {
    static constexpr const char* kDamage[] = {"SLIGHT", "MODERATE", "DESTROYED"};
    lines.push_back(std::string("DAMAGE ") + kDamage[std::min<int>(hud.damage, 3) - 1]);
  }

  const Canvas screen = Canvas::screen();
  const float line_px = static_cast<float>(p.batch.atlas().pixel_size()) + p.px(4);
  const float right = static_cast<float>(p.scale.width) - p.px(kStoresMargin);
  float baseline = p.cy + p.px(kStoresBaseline);
  for (const std::string& text : lines) {
    const float half = 0.5f * static_cast<float>(p.batch.atlas().text_width(text));
    p.batch.text(screen, text, std::min(p.cx + p.px(kTapeOffset), right - half), baseline,
                 Align::centre, p.colour);
    baseline += line_px;
  }
}

}  // namespace

double HudScale::ladder_offset_px(double pitch_rad, double elevation_rad) const {
  return focal_px * std::tan(pitch_rad - elevation_rad);
}

double HudScale::heading_offset_px(double heading_rad, double tick_rad) const {
  return delta_deg(tick_rad / kRadPerDeg, heading_rad / kRadPerDeg) * kHeadingPxPerDeg * unit_px;
}

HudScale hud_scale(int width, int height, double vfov_deg) {
  assert(width > 0 && height > 0 && vfov_deg > 0 && vfov_deg < 180);
  HudScale scale;
  scale.width = width;
  scale.height = height;
  scale.unit_px = height / 480.0;
  scale.focal_px = 0.5 * height / std::tan(0.5 * vfov_deg * kRadPerDeg);
  scale.font_px =
      std::max(kHudMinFontPx, static_cast<int>(std::lround(kHudFontPxAt480 * scale.unit_px)));
  scale.heading_label_baseline_px = std::round(kHeadingLabelRow * scale.unit_px);
  return scale;
}

Colour hud_colour() {
  return {0.35f, 1.0f, 0.45f, 1.0f};
}
Colour hud_shadow_colour() {
  return {0.0f, 0.0f, 0.0f, 0.6f};
}

void build_hud(const HudValues& values, const HudScale& scale, OverlayBatch& batch) {
  assert(batch.atlas().pixel_size() == scale.font_px);
  batch.clear();

  // values from outside: a non-finite one reads 0, tapes stop at a million
  const auto finite = [](double v, double limit) {
    return std::isfinite(v) ? std::clamp(v, -limit, limit) : 0.0;
  };
  const HudValues hud{finite(values.heading_rad, kMaxAngle_rad),
                      finite(values.pitch_rad, kMaxAngle_rad),
                      finite(values.roll_rad, kMaxAngle_rad),
                      finite(values.airspeed_mps, kMaxTape * kMpsPerKt),
                      finite(values.altitude_m, kMaxTape * kMetresPerFoot),
                      finite(values.load_factor_g, kMaxTape)};
  const float u = static_cast<float>(scale.unit_px);
  Pen pen{batch,
          scale,
          u,
          std::max(1.0f, std::round(2 * u)),
          std::round(0.5f * static_cast<float>(scale.width)),
          std::round(0.5f * static_cast<float>(scale.height)),
          hud_colour()};

  add_pitch_ladder(pen, hud);
  add_waterline(pen);
  add_heading_tape(pen, hud);

  // airspeed left in knots, altitude right in feet
  const double airspeed_kt = hud.airspeed_mps / kMpsPerKt;
  const double altitude_ft = hud.altitude_m / kMetresPerFoot;
  add_tape(pen, airspeed_kt, kAirspeedPxPerKt, 10, 20, -1.0f,
           format_int("%ld", std::lround(airspeed_kt)), "KT");
  add_tape(pen, altitude_ft, kAltitudePxPerFt, 100, 200, 1.0f,
           format_int("%ld", std::lround(altitude_ft)), "FT");

  // load factor under the airspeed tape
  const Canvas screen = Canvas::screen();
  batch.text(screen, format_number("G %.1f", hud.load_factor_g), pen.cx - pen.px(kTapeOffset),
             pen.cy + pen.px(kTapeHalfLength + 30), Align::centre, pen.colour);
  add_stores(pen, values);
}

}  // namespace disnode::render
