ellitrack_add_test(core error SOURCES error_test.cc LIBS ellitrack_core)
ellitrack_add_test(core parallel SOURCES parallel_test.cc LIBS ellitrack_core)
ellitrack_add_test(core folder SOURCES folder_test.cc LIBS ellitrack_core)
