cmake_minimum_required(VERSION 3.16)
project(primservo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The loop needs core, vs, visual_features, me and blob (vpDot2, the points); io only the image-file
# plugin (app/io/plugins) and the tests.
find_package(VISP 3.5 REQUIRED COMPONENTS visp_core visp_vs visp_visual_features visp_me visp_blob visp_io)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)

add_compile_options(-Wall -Wextra -Wno-deprecated-copy)

# The Python module primservo._core (python/bindings). Optional, so that the
# executable and the C++ tests build without Python's development files; ON
# when scikit-build-core drives the build (`pip install .`).
if(DEFINED SKBUILD)
  set(primservo_python_default ON)
else()
  set(primservo_python_default OFF)
endif()
option(PRIMSERVO_BUILD_PYTHON "Build the Python extension module primservo._core" ${primservo_python_default})
if(PRIMSERVO_BUILD_PYTHON)
  # the static libraries end up inside a shared module
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

add_subdirectory(visp_ext)
add_subdirectory(app)
add_subdirectory(bench)  # make bench: bench programs, not ctest tests
add_subdirectory(tools)
if(PRIMSERVO_BUILD_PYTHON)
  add_subdirectory(python/bindings)
endif()

if(DEFINED SKBUILD)
  set(primservo_tests_default OFF)  # a wheel needs the module, not the tests
else()
  set(primservo_tests_default ON)
endif()
option(PRIMSERVO_BUILD_TESTS "Build the C++ tests" ${primservo_tests_default})
if(PRIMSERVO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
