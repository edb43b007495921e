# primservo._core: pybind11 bindings over visp_ext and primservo_app.
# pybind11 comes from PyPI (>= 2.12, the first to support NumPy 2; Debian 12's
# pybind11-dev 2.10 writes 1-D arrays with zero strides under NumPy 2): a build
# requirement in pyproject.toml, found here through the interpreter's
# `python -m pybind11 --cmakedir` unless pybind11_DIR is given.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
if(NOT pybind11_DIR)
  execute_process(COMMAND ${Python_EXECUTABLE} -m pybind11 --cmakedir
                  OUTPUT_VARIABLE pybind11_DIR OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE pybind11_found)
  if(NOT pybind11_found EQUAL 0)
    message(FATAL_ERROR "pybind11 not found for ${Python_EXECUTABLE}: pip install 'pybind11>=2.12'")
  endif()
endif()
find_package(pybind11 2.12 CONFIG REQUIRED)

file(GLOB PRIMSERVO_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(_core ${PRIMSERVO_BINDING_SOURCES})
target_link_libraries(_core PRIVATE primservo_app)
install(TARGETS _core LIBRARY DESTINATION primservo)
# The image-file plugin (app/io/ImageFiles.h) beside the module, where run() looks for it.
install(TARGETS primservo_image_files LIBRARY DESTINATION primservo)
