# eval: the comparison figures (compare), the sensitivity medians
# (sensitivity_summary), the motion assets (motions), and
# `ellitrack compare` end to end (compare_cli).
ellitrack_add_test(eval compare SOURCES compare_test.cc LIBS ellitrack_eval ellitrack_body)
ellitrack_add_test(eval sensitivity_summary SOURCES sensitivity_summary_test.cc LIBS ellitrack_eval)
ellitrack_add_test(eval motions SOURCES motions_test.cc LIBS ellitrack_body ellitrack_io)
ellitrack_add_test(eval compare_cli SOURCES compare_cli_test.cc LIBS ellitrack_eval)
add_dependencies(test_eval_compare_cli ellitrack)
target_compile_definitions(test_eval_compare_cli PRIVATE ELLITRACK_BIN="$<TARGET_FILE:ellitrack>")
