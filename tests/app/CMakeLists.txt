# End-to-end tests of the ellitrack binary: `track` and `render` on a
# synthetic session written to a temp dir (tests/track/session_fixture.h).
ellitrack_add_test(app track_cli SOURCES track_cli_test.cc LIBS ellitrack_track nlohmann_json::nlohmann_json)
add_dependencies(test_app_track_cli ellitrack)
target_include_directories(test_app_track_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/track)
target_compile_definitions(test_app_track_cli PRIVATE ELLITRACK_BIN="$<TARGET_FILE:ellitrack>")

# `ellitrack demo`, reduced (3 frames at 384x288 on the CPU twin).
ellitrack_add_test(app demo_cli SOURCES demo_cli_test.cc LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_app_demo_cli ellitrack)
target_compile_definitions(test_app_demo_cli PRIVATE ELLITRACK_BIN="$<TARGET_FILE:ellitrack>")

# `ellitrack export`: .trc and .mot from small result CSVs.
ellitrack_add_test(app export_cli SOURCES export_cli_test.cc LIBS ellitrack_io)
add_dependencies(test_app_export_cli ellitrack)
target_compile_definitions(test_app_export_cli PRIVATE ELLITRACK_BIN="$<TARGET_FILE:ellitrack>")
