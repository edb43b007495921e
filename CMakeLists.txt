cmake_minimum_required(VERSION 3.16)
project(primservo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(VISP 3.5 REQUIRED COMPONENTS visp_core visp_vs visp_visual_features visp_me visp_io visp_robot visp_vision)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)

add_compile_options(-Wall -Wextra -Wno-deprecated-copy)

add_subdirectory(visp_ext)
add_subdirectory(app)
add_subdirectory(tools)

option(PRIMSERVO_BUILD_TESTS "Build the C++ tests" ON)
if(PRIMSERVO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
