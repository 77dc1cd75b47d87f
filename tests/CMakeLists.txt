# Each test file mirrors one source file: tests/<module>/<file>_test.cc.
# ellitrack_add_test(<module> <name> SOURCES ... LIBS ...)
function(ellitrack_add_test module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  set(target test_${module}_${name})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} ellitrack_test_main ellitrack_warnings ellitrack_options)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})  # tests/common/...
  # Paths are compiled in (ELLITRACK_SHARED_DIR / ELLITRACK_SOURCE_DIR in the
  # environment override them): catch_discover_tests cannot pass a list of
  # environment variables, so the environment carries only the validation flag.
  target_compile_definitions(${target} PRIVATE
    ELLITRACK_DEFAULT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    ELLITRACK_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # --warn NoTests: a test whose name filter matches nothing fails (a ';' in
  # a TEST_CASE name splits it into two such names).
  catch_discover_tests(${target} TEST_PREFIX "${module}/${name}: " EXTRA_ARGS --warn NoTests
    PROPERTIES ENVIRONMENT "ELLITRACK_VALIDATION=1")
endfunction()

add_library(ellitrack_test_main STATIC test_main.cc)
target_link_libraries(ellitrack_test_main PUBLIC Catch2::Catch2)

foreach(module core io camera body engine track eval synth app)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()
