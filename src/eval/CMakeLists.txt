# ellitrack_eval: comparing tracked results with the truth (issue 6):
# per-variable range / max / RMS / mean errors (the paper's Table 1) and
# per-joint 3-D distances and per-segment orientation errors free of the
# angle sequence, as text tables and JSON.
add_library(ellitrack_eval STATIC
  compare.cc
  sensitivity_summary.cc
)
target_include_directories(ellitrack_eval PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ellitrack_eval
  PUBLIC ellitrack_body ellitrack_io ellitrack_core nlohmann_json::nlohmann_json
  PRIVATE ellitrack_warnings ellitrack_options)
