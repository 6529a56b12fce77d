find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(posec_unit_tests
  unit/test_support.cpp
  unit/reader_fixtures_test.cpp
  unit/pose_reader_test.cpp
  unit/output_test.cpp
  unit/shortest_double_test.cpp
  unit/bvh_reader_test.cpp
  unit/bvh_stream_test.cpp
  unit/pose_stream_test.cpp
  unit/pose_json_stream_test.cpp
  unit/bvh_roundtrip_test.cpp
  unit/trs_test.cpp
  unit/gltf_reader_test.cpp
  unit/joint_types_test.cpp
  unit/fk_test.cpp
  unit/fk_batch_test.cpp
  unit/limits_test.cpp
  unit/option_ref_test.cpp
  unit/joint_edits_test.cpp
  unit/rename_map_test.cpp
  unit/skeleton_description_test.cpp
  unit/jacobian_test.cpp
  unit/kinematics_test.cpp
  unit/ik_test.cpp
  unit/skin_test.cpp
  unit/skinned_mesh_test.cpp
  unit/gltf_plain_nodes_test.cpp
  unit/plot_data_test.cpp
  unit/camera_test.cpp
  unit/cubic_fit_test.cpp
  unit/shared_inputs_test.cpp
  unit/bvh_parallel_test.cpp
  unit/parallel_test.cpp
  unit/pose_csv_parallel_test.cpp
  unit/world_csv_parallel_test.cpp
)
# hwy: fk_batch_test checks posec's choice of instruction set against libhwy's detection.
target_link_libraries(posec_unit_tests PRIVATE posec nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main
                      hwy::hwy)
target_include_directories(posec_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(posec_unit_tests PRIVATE
  POSEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  POSEC_BINARY="$<TARGET_FILE:posec_cli>")
gtest_discover_tests(posec_unit_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(schema)
add_subdirectory(oracle)
add_subdirectory(malformed)

add_executable(posec_cli_tests
  cli/cli_test.cpp
  cli/batch_test.cpp
  cli/exact_values_test.cpp
  cli/units_test.cpp
  cli/roundtrip_matrix_test.cpp
  cli/diff_time_test.cpp
  cli/options_test.cpp
  cli/clip_edit_test.cpp
  cli/sniff_test.cpp
  cli/messages_test.cpp
  cli/jacobian_command_test.cpp
  cli/quantities_test.cpp
  cli/ik_command_test.cpp
  cli/render_command_test.cpp
  cli/plot_command_test.cpp
  cli/diff_picture_test.cpp
  cli/optimize_test.cpp
)
# cairo reads the rendered PNGs back (render_command_test.cpp).
target_link_libraries(posec_cli_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main PkgConfig::Cairo)
target_include_directories(posec_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(posec_cli_tests PRIVATE
  POSEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  POSEC_BINARY="$<TARGET_FILE:posec_cli>")
add_dependencies(posec_cli_tests posec_cli)
gtest_discover_tests(posec_cli_tests DISCOVERY_TIMEOUT 60)

# The consumer projects are built with this build's compiler and flags, so that they link its
# library (a sanitizer build included).
add_test(NAME install.consumer
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CXX_COMPILER} "${CMAKE_CXX_FLAGS}" "${CMAKE_EXE_LINKER_FLAGS}")
set_tests_properties(install.consumer PROPERTIES LABELS install)

add_test(NAME cli.nothing_lost COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/nothing_lost.sh $<TARGET_FILE:posec_cli>)
set_tests_properties(cli.nothing_lost PROPERTIES TIMEOUT 300)

# The layers: base ← model ← formats ← pipeline ← cli, no include reaching up.
add_test(NAME layers COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check_layers.sh ${PROJECT_SOURCE_DIR})

# bytes.samples, bytes.real: every output of a matrix of inputs x formats x options, byte for byte
# as the committed sha256 manifests (made with the posec of 3914ecd; see tests/bytes/check.sh,
# POSEC_BYTES_UPDATE=1 rewrites them). Skipped (77) on another FK SIMD target than the manifest's
# and, for bytes.real, without ../shared/data/bvh (or $POSEC_TEST_DATA). Label `bytes`.
foreach(set samples real)
  add_test(NAME bytes.${set}
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bytes/check.sh $<TARGET_FILE:posec_cli>
            ${PROJECT_SOURCE_DIR}/../shared/data/bvh ${PROJECT_SOURCE_DIR}/tests/bytes/manifest-${set}.txt --only ${set})
  set_tests_properties(bytes.${set} PROPERTIES SKIP_RETURN_CODE 77 LABELS bytes TIMEOUT 600)
endforeach()

# No function in src/ longer than 150 lines (universal-ctags measures them).
find_program(POSEC_CTAGS ctags)
if(POSEC_CTAGS)
  add_test(NAME function_lengths COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check_function_lengths.sh ${PROJECT_SOURCE_DIR} 150)
endif()

# ik.fit_real: every real BVH clip fitted back from its joint positions by `posec ik`: positions
# within 1e-6 × height on every frame, no joint turning more than in the source (a flip).
# Skipped (77) without ../shared/data/bvh (or $POSEC_TEST_DATA).
add_test(NAME ik.fit_real COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/ik_fit_real.sh $<TARGET_FILE:posec_cli>)
set_tests_properties(ik.fit_real PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
