add_library(ellitrack_core STATIC error.cc folder.cc parallel.cc)
target_include_directories(ellitrack_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ellitrack_core PUBLIC glm::glm Threads::Threads PRIVATE opencv_core ellitrack_warnings ellitrack_options)
