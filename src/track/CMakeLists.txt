# ellitrack_track: the generate-and-test search (issue 5): stage schedule,
# downhill-stepping optimisers, prediction, frame and sequence tracking;
# the session file and the run loop behind `ellitrack track` / `render`.
add_library(ellitrack_track STATIC
  schedule.cc
  optimiser.cc
  sensitivity.cc
  refine.cc
  prediction.cc
  moves.cc
  split.cc
  root_search.cc
  frame_tracker.cc
  lighting_toml.cc
  session.cc
  session_inputs.cc
  run.cc
  run_support.cc
  run_refine.cc
  refine_journal.cc
)
target_include_directories(ellitrack_track PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ellitrack_track
  PUBLIC ellitrack_engine ellitrack_body ellitrack_core ellitrack_io ellitrack_camera tomlplusplus::tomlplusplus
  PRIVATE ellitrack_warnings ellitrack_options)
target_include_directories(ellitrack_track SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
