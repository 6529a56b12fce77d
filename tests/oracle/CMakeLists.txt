# oracle.three_bvh: compares posec's world positions of every BVH clip in ../shared/data/bvh (or
# $POSEC_TEST_DATA) and samples/**/*.bvh with those three.js's BVHLoader computes
# (`posec compile FILE --bvh-position add`, max |Δ| <= 1e-5 x skeleton height). Skipped (exit code
# 77) when node, tests/oracle/node_modules/three (run `npm ci` in tests/oracle) or the data folder is
# missing.
add_test(NAME oracle.three_bvh
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/oracle/three_bvh_check.sh $<TARGET_FILE:posec_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(oracle.three_bvh PROPERTIES SKIP_RETURN_CODE 77 LABELS oracle TIMEOUT 600)
