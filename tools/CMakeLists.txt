# Tools beside primservo, not part of it: bare_me_track, the bare-ViSP baseline of
# `primservo-harness compare-trackers`. Built with the project; not a ctest test.
add_executable(bare_me_track bare_me_track.cpp)
target_link_libraries(bare_me_track PRIVATE ${VISP_LIBRARIES} CLI11::CLI11)
target_include_directories(bare_me_track SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
