# Bench programs for `make bench` (scripts/bench.sh): built with the project,
# never registered with ctest. Each prints one JSON object on stdout.
foreach(name bench_render bench_control bench_tracking)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE primservo_app)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()
target_link_libraries(bench_render PRIVATE opencv_imgcodecs)  # --dump only
