// C++ ConfigError -> primservo.ConfigError (a ValueError, with .key), so that
// bad input is one exception whatever layer found it.

#include "Bindings.h"
#include "Task.h"

namespace primservo::bindings {

void bindErrors(py::module_ &) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError &error) {
      py::object cls = py::module_::import("primservo._errors").attr("ConfigError");
      py::object instance = cls(error.what(), error.key());
      PyErr_SetObject(cls.ptr(), instance.ptr());
    }
  });
}

}  // namespace primservo::bindings
