# ellitrack-calibrate: calibration command line tool (see docs/calibration.md).
add_executable(ellitrack-calibrate
  main.cc
  common.cc
  cmd_dlt.cc
  cmd_intrinsics.cc
  cmd_convert.cc
  cmd_check.cc
)
target_link_libraries(ellitrack-calibrate PRIVATE ellitrack_camera ellitrack_io CLI11::CLI11 ellitrack_warnings ellitrack_options)
