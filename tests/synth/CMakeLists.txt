# ellitrack_synth: the synthetic-truth generator (src/synth, docs/synth.md).
foreach(name scene capsule target_body target_render sensor motion synth)
  ellitrack_add_test(synth ${name} SOURCES ${name}_test.cc LIBS ellitrack_synth)
endforeach()
# End-to-end: the ellitrack binary's `synth` command, then `track` on its output.
ellitrack_add_test(synth synth_cli SOURCES synth_cli_test.cc LIBS ellitrack_synth)
add_dependencies(test_synth_synth_cli ellitrack)
target_compile_definitions(test_synth_synth_cli PRIVATE ELLITRACK_BIN="$<TARGET_FILE:ellitrack>")
