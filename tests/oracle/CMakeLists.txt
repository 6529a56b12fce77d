# oracle.three_bvh: compares posec's world positions of every BVH clip in ../shared/data/bvh (or
# $POSEC_TEST_DATA) and samples/**/*.bvh with those three.js's BVHLoader computes
# (`posec compile FILE --bvh-position add`, max |Δ| <= 1e-5 x skeleton height). Skipped (exit code
# 77) when node, tests/oracle/node_modules/three (run `npm ci` in tests/oracle) or the data folder is
# missing.
add_test(NAME oracle.three_bvh
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/oracle/three_bvh_check.sh $<TARGET_FILE:posec_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(oracle.three_bvh PROPERTIES SKIP_RETURN_CODE 77 LABELS oracle TIMEOUT 600)

# oracle.gltf: posec's glTF/GLB output for the samples (arm, humanoid, showcase with every joint
# type and its split nodes, samples/**/*.bvh) and every BVH clip in ../shared/data/bvh (or
# $POSEC_TEST_DATA): the Khronos glTF-Validator must report 0 errors and 0 warnings on every file
# written (validate_gltf.mjs); three.js's GLTFLoader + AnimationMixer must give every skin joint's
# world position within 1e-5 x skeleton height of `posec compile … --csv positions` in metres
# (three_gltf_positions.mjs, compare_positions.mjs); and posec's reader must give the same positions
# back, directly and through BVH (GLB → BVH → positions). Skipped (exit code 77) when node,
# tests/oracle/node_modules (three, gltf-validator: run `npm ci` in tests/oracle) or the data
# folder is missing.
add_test(NAME oracle.gltf
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/oracle/gltf_check.sh $<TARGET_FILE:posec_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(oracle.gltf PROPERTIES SKIP_RETURN_CODE 77 LABELS oracle TIMEOUT 900)

# oracle.gltf_optimize: `--optimize TOL` (0.1 mm, 1 mm, 1 cm) on every BVH clip in ../shared/data/bvh
# (or $POSEC_TEST_DATA): the Khronos glTF-Validator reports 0 errors and 0 warnings, three.js's
# GLTFLoader + AnimationMixer sampling the reduced file at every source frame time puts every
# joint within TOL of the source's positions, and posec diff agrees. Skipped (77) as oracle.gltf.
add_test(NAME oracle.gltf_optimize
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/oracle/gltf_optimize_check.sh $<TARGET_FILE:posec_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(oracle.gltf_optimize PROPERTIES SKIP_RETURN_CODE 77 LABELS oracle TIMEOUT 900)

# oracle.pinocchio: posec's Jacobians (`posec jacobian --quaternions increment`, at joint origins
# and at points of their frames) against Pinocchio's computeJointJacobians / computeFrameJacobian
# (LOCAL_WORLD_ALIGNED) on random chains of a free flyer, revolute and prismatic joints about any
# axis and spherical ZYX joints, within 1e-9 (pinocchio_jacobian.py). Skipped (exit code 77) when
# tests/oracle/.venv (tools/test.sh, from requirements.txt) or its pinocchio is missing (venv_run.sh).
add_test(NAME oracle.pinocchio
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/oracle/venv_run.sh ${PROJECT_SOURCE_DIR} pinocchio pinocchio_jacobian.py
          $<TARGET_FILE:posec_cli>)
set_tests_properties(oracle.pinocchio PROPERTIES SKIP_RETURN_CODE 77 LABELS oracle TIMEOUT 300)

# oracle.kinematics: posec's velocities, accelerations and angular velocities and accelerations (world
# and body axes) of every real BVH clip in ../shared/data/bvh (or $POSEC_TEST_DATA) against numpy
# computing them from posec's world matrices with the README's formulas (kinematics_oracle.py),
# within 1e-9 of each quantity's scale. Skipped (exit code 77) when the venv, numpy or the data
# folder is missing.
add_test(NAME oracle.kinematics
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/oracle/venv_run.sh ${PROJECT_SOURCE_DIR} numpy kinematics_oracle.py
          $<TARGET_FILE:posec_cli> ${PROJECT_SOURCE_DIR}/../shared/data/bvh)
set_tests_properties(oracle.kinematics PROPERTIES SKIP_RETURN_CODE 77 LABELS oracle TIMEOUT 900)

# oracle.ik_closed_form: `posec ik`'s "reached" as an independent FK sees it. Targets made by
# `posec compile` (positions of every joint; matrices of a few effectors) from the arm and humanoid
# clips, the showcase's sweep (every joint type, frames put between its keyframes) and a random walk
# of arm7 must be solved (exit 0) to poses that closed_form_fk.py (not posec's FK) puts within
# 1e-6 x the targets' largest extent along an axis and 1e-6 rad (polar factor below scales and
# shears), every DoF within its limits, no NaN, posec's --report giving the same residuals; on the
# sweep's keyframes and independent arm7 poses (where a local minimum is allowed) only what the
# report calls reached is held to that; an unreachable target on a two-link planar arm must give
# exit 1 and the analytic closest pose (elbow at its limit) within 1e-5° (ik_closed_form_check.sh,
# ik_residuals.py). Skipped (exit code 77) when python3 is missing.
add_test(NAME oracle.ik_closed_form
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/oracle/ik_closed_form_check.sh $<TARGET_FILE:posec_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(oracle.ik_closed_form PROPERTIES SKIP_RETURN_CODE 77 LABELS oracle TIMEOUT 120)

# corpus.gltf_validator: posec over the Khronos glTF-Validator's own test corpus in
# ../shared/data/gltf-validator (or $POSEC_TEST_DATA/../gltf-validator): each file's validator
# verdict beside posec's; every valid file with nodes read, every valid file without nodes refused
# as such, every invalid file read listed with why, every refusal naming its JSON pointer, GLB byte
# or LINE:COL, nothing left behind, no crash or hang (the sanitize build runs it too); and the world
# positions of every valid file read against three.js's GLTFLoader + AnimationMixer when
# tests/oracle/node_modules is there (gltf_validator_corpus.py). Skipped (77) without the corpus.
add_test(NAME corpus.gltf_validator
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/oracle/gltf_validator_corpus.sh $<TARGET_FILE:posec_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(corpus.gltf_validator PROPERTIES SKIP_RETURN_CODE 77 LABELS corpus TIMEOUT 900)
