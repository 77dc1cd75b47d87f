// The `[lighting]` table shared by session files (track/session.h) and synth
// scene files (synth/scene.h):
//
//   [lighting]
//   ambient = 0.25                    # factor on the albedo everywhere
//   [[lighting.light]]                # point or spot light (engine/types.h)
//   position = [0, 0, 3]              # required; metres, world frame (z up)
//   direction = [0, 0, -1]            # spot axis, normalised on reading
//   cone_half_angle = 180             # degrees; < 180 makes a spot light
//   penumbra = 0                      # degrees of smooth fall-off inside the cone
//   intensity = 1.0
//
// Errors are InputError "<file>: lighting.light[i].<key>: <reason>".
#pragma once

#include <string>

#include "engine/types.h"
#include "track/toml_fields.h"

namespace ellitrack::track {

// Reads the table `f` into `lighting`: ambient keeps its value when absent;
// [[light]] tables are appended. Returns whether there was any [[light]].
bool ParseLighting(const Fields& f, engine::Lighting& lighting);

// `lighting` as TOML text ("[lighting]" and its "[[lighting.light]]" tables)
// that ParseLighting reads back to the same values (doubles written exactly).
std::string FormatLightingToml(const engine::Lighting& lighting);

}  // namespace ellitrack::track
