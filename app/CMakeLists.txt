# The primservo application: everything but main() lives in primservo_app so
# that the tests call the same functions the command line does.
# The sources live in one folder per stage (README "Layout"); every folder is
# an include directory, so that #include "LineTracker.h" works from anywhere.
# "." keeps a file added at app/'s top level building until it finds its folder.
set(PRIMSERVO_APP_FOLDERS . task primitives render track loop io commands)
set(PRIMSERVO_APP_SOURCES)
set(PRIMSERVO_APP_INCLUDES)
foreach(folder ${PRIMSERVO_APP_FOLDERS})
  file(GLOB folder_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  list(APPEND PRIMSERVO_APP_SOURCES ${folder_sources})
  list(APPEND PRIMSERVO_APP_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/${folder})
endforeach()
list(REMOVE_ITEM PRIMSERVO_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/commands/main.cpp)
add_library(primservo_app STATIC ${PRIMSERVO_APP_SOURCES})
target_include_directories(primservo_app PUBLIC ${PRIMSERVO_APP_INCLUDES})
# No visp_io, no OpenCV video or codecs here: they and their ~220 shared
# libraries live in the image-file plugin, loaded when a run reads or writes
# image files (ImageFiles.h), so that every other process starts fast.
target_link_libraries(primservo_app PUBLIC visp_ext visp_blob yaml-cpp CLI11::CLI11 nlohmann_json::nlohmann_json opencv_core
                      opencv_imgproc gsl ${CMAKE_DL_LIBS})
target_include_directories(primservo_app SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

add_library(primservo_image_files MODULE io/plugins/ImageFilesPlugin.cpp)
target_include_directories(primservo_image_files PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/io)
target_include_directories(primservo_image_files SYSTEM PRIVATE ${VISP_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(primservo_image_files PRIVATE visp_core visp_io opencv_core opencv_videoio)
set_target_properties(primservo_image_files PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
set_source_files_properties(io/ImageFiles.cpp PROPERTIES COMPILE_DEFINITIONS
                            "PRIMSERVO_IMAGE_FILES_PLUGIN=\"$<TARGET_FILE:primservo_image_files>\"")
add_dependencies(primservo_app primservo_image_files)

add_executable(primservo commands/main.cpp)
target_link_libraries(primservo PRIVATE primservo_app)
set_target_properties(primservo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
