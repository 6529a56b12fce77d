# A project that bakes assets with the installed posec package (find_package + posec_bake).
cmake_minimum_required(VERSION 3.25)
project(posec_bake_consumer LANGUAGES CXX)
find_package(posec REQUIRED)
posec_bake(TARGET arm_assets
  SKELETON "${ASSET_DIR}/arm.skeleton.json"
  INPUTS "${ASSET_DIR}/wave.pose.csv" "${ASSET_DIR}/reach.pose.json"
  OUTPUT_DIR "${CMAKE_BINARY_DIR}/assets"
  FORMAT glb)
posec_bake(TARGET mocap_assets
  INPUTS "${ASSET_DIR}/odd_forms.bvh"
  OUTPUT_DIR "${CMAKE_BINARY_DIR}/assets"
  FORMAT glb
  OPTIONS --mesh none)
