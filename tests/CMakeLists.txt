find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per file in tests/cpp, each registered test by test.
file(GLOB PRIMSERVO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/test_*.cpp)
foreach(source ${PRIMSERVO_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  # support_unique_tmpdir.cpp: a temp folder of its own for every test process.
  add_executable(${name} ${source} ${CMAKE_CURRENT_SOURCE_DIR}/cpp/support_unique_tmpdir.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
  target_link_libraries(${name} PRIVATE primservo_app ${VISP_LIBRARIES} GTest::gtest GTest::gtest_main)  # tests read and write images
  target_compile_definitions(${name} PRIVATE
    PRIMSERVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PRIMSERVO_EXECUTABLE="$<TARGET_FILE:primservo>")
  add_dependencies(${name} primservo)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
