# Layered modules; each is a static library named ellitrack_<module>.
#   core -> io -> camera -> body -> engine -> track -> eval, synth -> app
foreach(module core io camera body engine track eval synth app)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()
