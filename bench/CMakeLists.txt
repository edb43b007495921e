# Bench programs for `make bench` (scripts/bench.sh): built with the project,
# never registered with ctest. Each prints one JSON object on stdout.
foreach(name bench_render bench_control bench_tracking)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE primservo_app)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()
target_link_libraries(bench_render PRIVATE opencv_imgcodecs)  # --dump only
target_link_libraries(bench_tracking PRIVATE visp_io)  # reads the frames
# Linked on purpose without primservo_app: the libraries the loop needs, no image files.
add_executable(bench_startup_floor bench_startup_floor.cpp)
target_include_directories(bench_startup_floor SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
target_link_libraries(bench_startup_floor PRIVATE visp_core visp_me visp_visual_features visp_vs yaml-cpp)
set_target_properties(bench_startup_floor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
