// The scene file of `ellitrack synth` (TOML): the cameras, the lights and the
// empty background the synthetic target body is rendered into.
//
// Frames and units: world frame, metres, right-handed, z up; in these scenes
// x is the anterior-posterior direction of travel and y lateral. Cameras are
// pinholes with optional lens distortion (camera/camera.h's model), image
// axes as OpenCV's (x right, y down, z along the optical axis), their pose
// stored as `cam_from_world`; pixel convention: the centre of the top-left
// pixel is at (0, 0); by default the principal point is the image centre
// ((width - 1) / 2, (height - 1) / 2), the pixels square, no roll and no
// distortion.
//
//   [[camera]]                       # one or more
//   name = "front"                   # required, unique, [A-Za-z0-9_-]
//   position = [6.0, 0.5, 1.4]       # required; camera centre, metres
//   look_at = [0.5, 0.0, 1.3]        # required; a point on the optical axis
//   width = 768                      # required; pixels
//   height = 576                     # required; pixels
//   hfov = 40                        # horizontal field of view, degrees, or ...
//   focal = 1000                     # ... focal length in pixels (exactly one of the two)
//   aspect = 1.0                     # fy / fx (non-square pixels), in [0.5, 2]
//   principal_point = [383.5, 287.5] # pixels, inside the image; default its centre
//   roll = 0                         # degrees about the optical axis (see SceneCamera)
//   distortion = [k1, k2, p1, p2, k3]  # OpenCV's model; default none; must not fold the image
//   [lighting]                       # as in session files (track/lighting_toml.h)
//   ambient = 0.3
//   [[lighting.light]]
//   position = [...]
//   [background]                     # the dim, mostly static empty scene
//   level = 0.12                     # mean grey, [0, 1]
//   texture = 0.04                   # amplitude of the smooth texture, grey levels / 255 ... [0, 1]
//   texture_px = 24                  # feature size of the texture, pixels (scales with --scale)
//   seed = 1                         # the texture's random seed
//
// Unknown keys are errors; errors are InputError "<file>: <key>: <reason>".
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "camera/camera.h"
#include "engine/types.h"

namespace ellitrack::synth {

struct SceneCamera {
  std::string name;
  glm::dvec3 position{0.0};  // metres, world
  glm::dvec3 look_at{0.0};   // metres, world
  int width = 0, height = 0;  // pixels
  double focal_px = 0.0;      // fx, pixels (hfov converted on reading)
  double aspect = 1.0;        // fy / fx
  std::optional<glm::dvec2> principal_point;  // pixels; nullopt: the image centre
  // Turn of the camera about its optical axis, degrees, after aiming it:
  // positive turns its x axis towards its y axis (clockwise seen from behind
  // the camera), so the scene turns anticlockwise in the image.
  double roll_deg = 0.0;
  std::array<double, 5> distortion{};  // k1, k2, p1, p2, k3 (camera::Camera)
};

struct Background {
  double level = 0.12;     // mean grey in [0, 1]
  double texture = 0.04;   // texture amplitude in [0, 1] (peak deviation from level)
  double texture_px = 24;  // texture feature size, pixels
  std::uint32_t seed = 1;
};

struct Scene {
  std::string file;  // as given (error messages)
  std::vector<SceneCamera> cameras;
  engine::Lighting lighting;  // without [[lighting.light]]: one point light above the cameras' mean centre
  Background background;
};

Scene LoadScene(const std::string& path);
// Same from text; `path` names the file in errors.
Scene ParseScene(const std::string& toml_text, const std::string& path);

// The scene with every image scaled by `scale` (> 0): sizes rounded (at
// least 1 px), focal lengths and the background's texture_px multiplied by
// the same factor, a given principal point moved with the pixel grid
// ((c + 0.5) scale - 0.5), so the field of view stays (a quick small preview).
// Distortion acts on normalised coordinates and stays.
Scene ScaledScene(const Scene& scene, double scale);

// The cameras (with their distortion) in scene order: what Calib.toml holds.
camera::CameraSet SceneCameras(const Scene& scene);
// The engine's views of the same cameras: their undistorted pinholes (same K
// and pose), which is what the tracker renders after undistorting the images.
std::vector<engine::View> SceneViews(const Scene& scene);

}  // namespace ellitrack::synth
