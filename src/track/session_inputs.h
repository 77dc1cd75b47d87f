// What a session's files give at run time: the matched calibration cameras,
// the engine's undistorted pinhole views, one frame source per camera (fields
// separated when asked), undistorted backgrounds, the sample rate, and the
// initial pose (pose CSV row, or digitised joint centres triangulated and
// fitted by IK).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "body/model.h"
#include "camera/camera.h"
#include "engine/types.h"
#include "io/frame_source.h"
#include "track/session.h"

namespace ellitrack::track {

// Largest shortfall (pixels, right / bottom) of a frame against its
// calibration's image size that is accepted with a warning (H.264 pads
// 1080 rows to 1088: the calibration then says 1088).
inline constexpr int kMaxPaddingPx = 16;

class SessionInputs {
 public:
  // Opens every camera's input and background and reads the calibration.
  // Throws InputError naming the file at fault (missing / unreadable input,
  // size mismatch, unknown camera name, camera count mismatch).
  explicit SessionInputs(const Session& session);

  int num_views() const { return static_cast<int>(views_.size()); }
  // Calibration camera of each session camera (distorted; width/height = the frames').
  const camera::CameraSet& cameras() const { return cameras_; }
  // Undistorted pinhole of each camera (level 0), what the engine renders.
  const std::vector<engine::View>& views() const { return views_; }
  // Undistorted background per view; empty when the session has none.
  const std::vector<cv::Mat>& backgrounds() const { return backgrounds_; }
  // Samples (frames, or fields when separated) per second.
  double rate() const { return rate_; }
  // Frames (or fields) every input has.
  int frame_count() const { return frame_count_; }
  // One line per accepted oddity (padding, differing frame counts).
  const std::vector<std::string>& warnings() const { return warnings_; }

  // Frame (or field) k of every view, undistorted, RGB8. Throws InputError
  // from the source for a missing or unreadable frame.
  std::vector<cv::Mat> ReadFrame(int k);

 private:
  std::vector<std::unique_ptr<io::FrameSource>> sources_;
  camera::CameraSet cameras_;
  std::vector<engine::View> views_;
  std::vector<cv::Mat> map_x_, map_y_;  // per view; empty when the camera has no distortion
  std::vector<cv::Mat> backgrounds_;
  double rate_ = 25.0;
  int frame_count_ = 0;
  std::vector<std::string> warnings_;
};

// The session's lighting; the default light (no [[lighting.light]]) is a
// point light of intensity 0.75 at the mean camera centre.
engine::Lighting SessionLighting(const Session& session, const camera::CameraSet& cameras);

// The pose of the first frame, within the model's limits. Throws InputError
// naming the session key (or the digitised file) when it cannot be made,
// lies outside the limits, or is in no camera's image (no joint centre or
// tip within half an image of any image: a calibration in other units).
// From digitised points, `warnings` (when given) gets one line per point
// whose views disagree by more than 10 px RMS, and one when the body's fit
// leaves a point more than 0.10 m from its triangulated position.
body::Pose InitialPose(const Session& session, const camera::CameraSet& cameras,
                       std::vector<std::string>* warnings = nullptr);

}  // namespace ellitrack::track
