// Body model files (TOML). Layout (all keys required unless marked optional;
// lengths in metres, angles in degrees, density kg/m^3, colour linear RGB):
//
//   format = "ellitrack-body-model"   # required, version = 1
//   version = 1
//   name = "adult"                    # optional
//   notes = "..."                     # optional free text
//   [root.limits]                     # optional: root DoF limits [min, max], all six
//   x = [-1e4, 1e4]  y = [...]  z = [...]  somersault = [...]  tilt = [...]  twist = [...]
//                                     # default kDefaultRootLimits (model.h): +-10 km,
//                                     # +-3600 deg (ten turns), tilt +-90 deg
//
//   [[segment]]                       # first segment = root (no parent, no joint)
//   name = "abdomen"
//   parent = "pelvis"                 # name of an earlier or later segment
//   tip = [0, 0, 0.3]                 # optional distal point, segment frame
//   [segment.joint]
//   name = "lumbar"
//   offset = [0, 0, 0.1]              # joint centre in the parent frame
//   axes = ["+y", "-x", "+z"]         # axes of flexion, abduction, rotation
//   order = ["flexion", "abduction", "rotation"]   # optional, this default
//   limits = { flexion = [-30, 60], abduction = [-35, 35], rotation = [-30, 30] }
//   [[segment.solid]]
//   name = "abdomen"
//   centre = [0, 0, 0.05]             # segment frame
//   semi_axes = [0.1, 0.15, 0.06]     # along the solid's x, y, z
//   orientation = [0, 0, 0]           # optional; degrees (a, b, c):
//                                     # segment_from_solid = Rz(c) Ry(b) Rx(a)
//   colour = [0.8, 0.2, 0.2]
//   density = 1010
//
// Errors are InputError naming the file and the field: all missing keys are
// listed by name in one message; negative lengths, unknown parents, cycles,
// bad axes etc. are reported by ValidateModel (model.h) or the loader.
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "body/model.h"

namespace ellitrack::body {

BodyModel LoadModel(const std::string& path);
// `file` only names the source in error messages.
BodyModel ParseModel(const std::string& toml_text, const std::string& file);

// TOML text of `model` (lengths to 1 um, angles to 1e-6 deg), readable by ParseModel.
std::string FormatModel(const BodyModel& model);
// Writes FormatModel(model) to `path`; throws InputError if it cannot.
void SaveModel(const BodyModel& model, const std::string& path);

// segment_from_solid <-> orientation angles (degrees, a, b, c):
// Rz(c) Ry(b) Rx(a).
glm::dmat3 OrientationMatrix(const glm::dvec3& degrees);
glm::dvec3 OrientationAngles(const glm::dmat3& segment_from_solid);

}  // namespace ellitrack::body
