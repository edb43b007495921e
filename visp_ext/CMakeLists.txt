# visp_ext: the paper's mathematics on top of ViSP (features, task function,
# secondary costs, linkage analysis). No I/O, no command line.
file(GLOB VISP_EXT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(visp_ext STATIC ${VISP_EXT_SOURCES})
target_include_directories(visp_ext PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(visp_ext SYSTEM PUBLIC ${VISP_INCLUDE_DIRS})
target_link_libraries(visp_ext PUBLIC visp_core visp_vs visp_visual_features visp_me)
