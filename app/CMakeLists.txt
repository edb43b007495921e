# The primservo application: everything but main() lives in primservo_app so
# that the tests call the same functions the command line does.
file(GLOB PRIMSERVO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM PRIMSERVO_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(primservo_app STATIC ${PRIMSERVO_APP_SOURCES})
target_include_directories(primservo_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(primservo_app PUBLIC visp_ext yaml-cpp CLI11::CLI11 nlohmann_json::nlohmann_json gsl ${OpenCV_LIBS})
target_include_directories(primservo_app SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

add_executable(primservo main.cpp)
target_link_libraries(primservo PRIVATE primservo_app)
set_target_properties(primservo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
