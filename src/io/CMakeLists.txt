# ellitrack_io: frame sources (image sequences, video, interlaced fields) and
# result files (pose/joints CSV, summary.json, PNG, montage video).
add_library(ellitrack_io STATIC
  image_file.cc
  quiet_logs.cc
  frame_source.cc
  image_sequence.cc
  video_source.cc
  fields.cc
  frame_csv.cc
  result_csv.cc
  opensim_files.cc
  summary_json.cc
  montage.cc
)
target_include_directories(ellitrack_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ellitrack_io
  PUBLIC ellitrack_core ${OpenCV_LIBS} nlohmann_json::nlohmann_json
  PRIVATE OpenImageIO::OpenImageIO ellitrack_warnings ellitrack_options)
# OpenCV 4.6 headers warn under C++20 (-Wdeprecated-enum-enum-conversion).
target_include_directories(ellitrack_io SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
