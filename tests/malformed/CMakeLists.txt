# The malformed-input corpus (issue 6): every input in expected.tsv must make posec exit 2 with an
# error naming the file and the fault's location, without a crash, a sanitizer report, or a file
# left behind. The large inputs are made at test time by generate.sh.
add_test(NAME malformed.corpus
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:posec_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(malformed.corpus PROPERTIES LABELS malformed TIMEOUT 600)
