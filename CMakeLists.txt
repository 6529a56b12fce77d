cmake_minimum_required(VERSION 3.25)
project(posec VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Pose compiler and BVH/glTF converter")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The tests and benchmarks need packages that only `tools/install-deps.sh --tests` installs
# (GoogleTest, Google Benchmark), so they are built only when asked for, as tools/test.sh does.
option(POSEC_BUILD_TESTS "Build the test suite (needs GoogleTest)" OFF)
option(POSEC_BUILD_BENCH "Build the benchmarks in bench/ (needs Google Benchmark)" OFF)
option(POSEC_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
option(POSEC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

include(GNUInstallDirs)

find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(FastFloat REQUIRED)
find_package(Threads REQUIRED)
# Highway (libhwy-dev, headers): SIMD kernels per instruction set, contrib/math's Sin and Cos.
find_package(hwy REQUIRED)
# Eigen (libeigen3-dev, headers): the linear algebra of Jacobians.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# meshoptimizer (libmeshoptimizer-dev): EXT_meshopt_compression of the glTF writer's buffers.
find_package(meshoptimizer REQUIRED)
# cairo draws every picture (PNG, SVG, PDF); Debian ships it with a pkg-config file, not a CMake
# package, so it is found through CMake's pkg-config module.
find_package(PkgConfig REQUIRED)
pkg_check_modules(Cairo REQUIRED IMPORTED_TARGET GLOBAL cairo)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports impossible overlaps in inlined std::string concatenation (GCC bug 105329).
  add_compile_options(-Wno-restrict)
endif()
if(POSEC_WARNINGS_AS_ERRORS)
  add_compile_options(-Werror)
endif()

configure_file(src/cli/version.hpp.in ${PROJECT_BINARY_DIR}/generated/posec/version.hpp @ONLY)

add_library(posec
  src/model/skeleton.cpp
  src/model/joint_builder.cpp
  src/model/fk.cpp
  src/model/jacobian.cpp
  src/model/ik.cpp
  src/model/ik_step.cpp
  src/model/ik_euler.cpp
  src/model/two_bone_ik.cpp
  src/model/skin.cpp
  src/model/skin_mesh.cpp
  src/model/camera.cpp
  src/model/kinematics.cpp
  src/model/sin_cos_array.cpp
  src/model/fk_batch.cpp
  src/model/trs_batch.cpp
  src/model/simd_targets.cpp
  src/model/limits.cpp
  src/model/joint_channels.cpp
  src/model/joint_edits.cpp
  src/pipeline/describe.cpp
  src/pipeline/describe_input.cpp
  src/base/suggest.cpp
  src/base/diagnostics.cpp
  src/formats/text_input.cpp
  src/formats/json_document.cpp
  src/formats/skeleton_json_reader.cpp
  src/formats/pose_json_reader.cpp
  src/formats/json_pull.cpp
  src/formats/pose_csv_reader.cpp
  src/formats/pose_reader.cpp
  src/base/number_format.cpp
  src/base/shortest_double.cpp
  src/formats/output_file.cpp
  src/formats/world_csv_writer.cpp
  src/formats/jacobian_csv_writer.cpp
  src/formats/ik_targets_csv_reader.cpp
  src/formats/ik_targets_json_reader.cpp
  src/formats/ik_report_writer.cpp
  src/formats/picture_drawing.cpp
  src/formats/picture_mesh.cpp
  src/formats/picture_writer.cpp
  src/formats/picture_surface.cpp
  src/formats/plot_writer.cpp
  src/formats/diff_picture_writer.cpp
  src/formats/kinematics_csv_writer.cpp
  src/base/parallel.cpp
  src/model/frame_source.cpp
  src/model/skeleton_compare.cpp
  src/formats/format_table.cpp
  src/formats/open_input.cpp
  src/formats/bvh_source.cpp
  src/formats/gltf_source.cpp
  src/formats/gltf_facts.cpp
  src/formats/skeleton_json_source.cpp
  src/formats/pose_source.cpp
  src/formats/world_csv_output.cpp
  src/formats/bvh_output.cpp
  src/formats/skeleton_json_output.cpp
  src/formats/gltf_output.cpp
  src/pipeline/adapters/relabel_rate.cpp
  src/pipeline/adapters/resample.cpp
  src/pipeline/adapters/limits.cpp
  src/pipeline/adapters/length_units.cpp
  src/pipeline/adapters/frame_range.cpp
  src/pipeline/adapters/joint_edits.cpp
  src/pipeline/compile.cpp
  src/pipeline/jacobian.cpp
  src/pipeline/ik.cpp
  src/pipeline/ik_problem.cpp
  src/pipeline/ik_source.cpp
  src/pipeline/plot.cpp
  src/model/euler.cpp
  src/model/trs.cpp
  src/formats/gltf_writer.cpp
  src/formats/gltf_write_nodes.cpp
  src/formats/gltf_write_skin.cpp
  src/formats/gltf_skinned_mesh.cpp
  src/formats/gltf_write_tracks.cpp
  src/formats/gltf_reduce_tracks.cpp
  src/formats/gltf_shared_inputs.cpp
  src/formats/gltf_meshopt.cpp
  src/formats/gltf_cubic_fit.cpp
  src/formats/gltf_write_document.cpp
  src/formats/gltf_reader.cpp
  src/formats/gltf_accessor.cpp
  src/formats/gltf_node_forest.cpp
  src/formats/gltf_animation_channels.cpp
  src/formats/gltf_joint_chains.cpp
  src/formats/gltf_clip_sampling.cpp
  src/formats/gltf_input.cpp
  src/formats/gltf_glb.cpp
  src/formats/gltf_check_data.cpp
  src/formats/gltf_check_scene.cpp
  src/formats/gltf_check_unread.cpp
  src/formats/gltf_uri.cpp
  src/formats/gltf_used_parts.cpp
  src/formats/gltf_model_build.cpp
  src/formats/gltf_files.cpp
  src/formats/bvh_reader.cpp
  src/formats/bvh_writer.cpp
  src/formats/skeleton_json_writer.cpp
  src/formats/pose_writer.cpp
  src/pipeline/validate.cpp
  src/pipeline/diff.cpp
  src/pipeline/diff_inputs.cpp
  src/pipeline/diff_picture.cpp
  src/pipeline/batch.cpp
  src/model/length_units.cpp
  src/formats/formats.cpp
  src/model/resample.cpp
  src/formats/world_csv_reader.cpp
  src/formats/rename_map_reader.cpp
)
add_library(posec::posec ALIAS posec)
target_include_directories(posec
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(posec
  PUBLIC glm::glm
  PRIVATE nlohmann_json::nlohmann_json FastFloat::fast_float TinyGLTF::TinyGLTF Threads::Threads PkgConfig::Cairo
          meshoptimizer::meshoptimizer)
# Highway's headers only: posec chooses the instruction set itself (src/model/simd_targets.hpp), so it
# does not load libhwy.so, whose static initializer costs about 8 ms per process.
target_include_directories(posec SYSTEM PRIVATE $<TARGET_PROPERTY:hwy::hwy,INTERFACE_INCLUDE_DIRECTORIES>)
# Eigen is headers only, used in src/ alone: no link dependency for the installed package.
target_include_directories(posec SYSTEM PRIVATE $<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>)
set_target_properties(posec PROPERTIES EXPORT_NAME posec POSITION_INDEPENDENT_CODE ON)

add_executable(posec_cli
  src/cli/main.cpp
  src/cli/jacobian_command.cpp
  src/cli/ik_command.cpp
  src/cli/render_command.cpp
  src/cli/plot_command.cpp
  src/cli/common_options.cpp
  src/cli/option_checks.cpp
  src/cli/option_names.cpp
  src/cli/input_options.cpp
  src/cli/clip_options.cpp
  src/cli/quantity_options.cpp
  src/cli/pipeline_options.cpp
  src/cli/output_options.cpp
  src/cli/progress.cpp
  src/cli/compile_command.cpp
  src/cli/info_command.cpp
  src/cli/formats_command.cpp
  src/cli/diff_command.cpp
  src/cli/validate_command.cpp
)
target_link_libraries(posec_cli PRIVATE posec CLI11::CLI11)
target_include_directories(posec_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
set_target_properties(posec_cli PROPERTIES OUTPUT_NAME posec)

install(TARGETS posec EXPORT posecTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS posec_cli EXPORT posecToolTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set_target_properties(posec_cli PROPERTIES EXPORT_NAME tool)
install(EXPORT posecToolTargets NAMESPACE posec:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/posec)
install(FILES cmake/posecBake.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/posec)
install(FILES tools/posec-completion.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
  RENAME posec)
install(DIRECTORY include/posec DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/generated/posec/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/posec)
install(DIRECTORY schemas/ DESTINATION ${CMAKE_INSTALL_DATADIR}/posec/schemas)
install(EXPORT posecTargets NAMESPACE posec::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/posec)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/posecConfig.cmake.in
  ${PROJECT_BINARY_DIR}/posecConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/posec)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/posecConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/posecConfig.cmake ${PROJECT_BINARY_DIR}/posecConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/posec)

if(POSEC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(POSEC_BUILD_FUZZ AND EXISTS ${PROJECT_SOURCE_DIR}/tests/fuzz/CMakeLists.txt)
  add_subdirectory(tests/fuzz)
endif()
if(POSEC_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
