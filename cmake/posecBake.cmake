# posec_bake(TARGET name INPUTS file… OUTPUT_DIR dir [FORMAT glb] [SKELETON file] [OPTIONS arg…])
#
# Bakes each input with the posec tool: `posec convert INPUT` (BVH, glTF, posec skeleton) or, with
# SKELETON, `posec compile SKELETON INPUT` (INPUT a pose file). The output keeps the input's name
# with FORMAT's extension, in OUTPUT_DIR. Every command writes a depfile, so an output is baked again
# exactly when a file it read has changed. TARGET is a custom target that builds them all.
function(posec_bake)
  cmake_parse_arguments(PARSE_ARGV 0 ARG "" "TARGET;OUTPUT_DIR;FORMAT;SKELETON" "INPUTS;OPTIONS")
  if(NOT ARG_TARGET OR NOT ARG_INPUTS OR NOT ARG_OUTPUT_DIR)
    message(FATAL_ERROR "posec_bake: TARGET, INPUTS and OUTPUT_DIR are required")
  endif()
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "posec_bake: unknown arguments: ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT ARG_FORMAT)
    set(ARG_FORMAT glb)
  endif()
  get_filename_component(output_dir "${ARG_OUTPUT_DIR}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  set(skeleton "")
  if(ARG_SKELETON)
    get_filename_component(skeleton "${ARG_SKELETON}" ABSOLUTE)
  endif()
  set(outputs "")
  foreach(input IN LISTS ARG_INPUTS)
    get_filename_component(input_path "${input}" ABSOLUTE)
    get_filename_component(name "${input_path}" NAME)
    string(REGEX REPLACE "\\.[^.]*$" "" stem "${name}")
    set(output "${output_dir}/${stem}.${ARG_FORMAT}")
    if(skeleton)
      set(command compile "${skeleton}" "${input_path}")
    else()
      set(command convert "${input_path}")
    endif()
    add_custom_command(
      OUTPUT "${output}"
      COMMAND "${CMAKE_COMMAND}" -E make_directory "${output_dir}"
      COMMAND posec::tool ${command} -o "${output}" --depfile "${output}.d" --quiet ${ARG_OPTIONS}
      DEPENDS "${input_path}" ${skeleton} posec::tool
      DEPFILE "${output}.d"
      COMMENT "posec: baking ${name}"
      VERBATIM)
    list(APPEND outputs "${output}")
  endforeach()
  add_custom_target(${ARG_TARGET} ALL DEPENDS ${outputs})
endfunction()
