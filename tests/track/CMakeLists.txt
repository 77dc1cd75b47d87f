foreach(name schedule optimiser sensitivity moves split root_search prediction frame_tracker refine refine_journal)
  ellitrack_add_test(track ${name} SOURCES ${name}_test.cc LIBS ellitrack_track)
endforeach()
# The session file, its inputs and the run loop (track/session.h, run.h).
foreach(name session run run_refine)
  ellitrack_add_test(track ${name} SOURCES ${name}_test.cc LIBS ellitrack_track)
endforeach()
