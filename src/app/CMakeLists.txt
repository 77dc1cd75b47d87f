add_executable(ellitrack main.cc cmd_bench.cc cmd_model.cc cmd_track.cc cmd_render.cc cmd_compare.cc cmd_synth.cc
  cmd_demo.cc cmd_export.cc)
target_link_libraries(ellitrack PRIVATE ellitrack_synth ellitrack_eval ellitrack_track ellitrack_engine ellitrack_body CLI11::CLI11
  ellitrack_warnings ellitrack_options)
# The default body model (session files without `model`); ELLITRACK_ASSET_DIR
# in the environment overrides it.
target_compile_definitions(ellitrack PRIVATE ELLITRACK_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
set_target_properties(ellitrack PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
