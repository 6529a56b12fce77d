# schema.ajv: validates schemas/*.schema.json, the samples, the JSON examples of docs/formats.md and
# tests/fixtures with ajv (tests/oracle). Skipped (exit code 77) when node is not installed or when
# tests/oracle/node_modules is missing (run `npm ci` in tests/oracle).
find_program(POSEC_NODE_EXECUTABLE NAMES node nodejs DOC "Node.js, for the schema test")

if(POSEC_NODE_EXECUTABLE)
  add_test(NAME schema.ajv
    COMMAND ${POSEC_NODE_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/oracle/validate_schemas.mjs ${PROJECT_SOURCE_DIR})
else()
  add_test(NAME schema.ajv
    COMMAND sh -c "echo 'node not found: schema.ajv skipped'; exit 77")
endif()

set_tests_properties(schema.ajv PROPERTIES SKIP_RETURN_CODE 77 LABELS schema)
