#pragma once
// Internal: the flight model stepping kLanes aircraft at once (dynamics/lanes.hpp), for the
// fleet. Not installed: its types carry the vector kernel's width.

#include "dynamics/lanes.hpp"
#include "dynamics/model.hpp"

namespace disnode::dyn {

// Up to kLanes aircraft of one airframe, all carried by quaternions, for advance_frame().
// Only the first count entries of each array are read (and the fleet fills only those, each
// frame: so they are not cleared).
struct LaneBatch {
  int count = 0;                      // aircraft in the batch, 1..kLanes
  State* states[kLanes];              // advanced in place
  const FrameInputs* inputs[kLanes];  // each aircraft's air and controls
};

// Advances the aircraft of a batch by one frame of frame_dt_s seconds, each in its own number of
// Heun steps of frame_dt_s / n, n = substeps_per_frame() at its airspeed as the frame begins: the
// same bits as those heun_step calls per aircraft (quaternion method), with one instruction
// doing the work of all kLanes aircraft. An aircraft stops, as heun_step would leave it, at a
// step that would make its state non-finite; bit i of the result is set when aircraft i stopped
// so.
unsigned advance_frame(const Airframe& airframe, const LaneBatch& batch, bool renormalise,
                       double frame_dt_s);

}  // namespace disnode::dyn
