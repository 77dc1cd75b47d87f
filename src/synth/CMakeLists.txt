# ellitrack_synth: synthetic multi-view sequences with their truth (issue 6),
# rendered by a CPU ray caster from a target body whose solids differ from the
# tracking model's ellipsoids (`ellitrack synth`, docs/synth.md).
add_library(ellitrack_synth STATIC
  scene.cc
  capsule.cc
  target_body.cc
  target_render.cc
  sensor.cc
  background.cc
  motion.cc
  synth.cc
)
target_include_directories(ellitrack_synth PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ellitrack_synth
  PUBLIC ellitrack_track ellitrack_engine ellitrack_body ellitrack_camera ellitrack_io ellitrack_core
         tomlplusplus::tomlplusplus opencv_core opencv_imgproc
  PRIVATE ellitrack_warnings ellitrack_options)
target_include_directories(ellitrack_synth SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
