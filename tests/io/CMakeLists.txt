foreach(name image_file image_sequence video_source frame_source fields frame_csv result_csv opensim_files summary_json
    montage)
  ellitrack_add_test(io ${name} SOURCES ${name}_test.cc LIBS ellitrack_io)
endforeach()
# Tests write 16-bit and grey images directly with OpenImageIO.
target_link_libraries(test_io_image_file PRIVATE OpenImageIO::OpenImageIO)
