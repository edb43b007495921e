// primservo._core: the C++ core of primservo for Python. The public API is the
// package primservo (python/primservo), which wraps these functions.

#include "Bindings.h"

PYBIND11_MODULE(_core, m) {
  using namespace primservo::bindings;
  m.doc() = "C++ core of primservo (ViSP 3.5.0): features, linkage, task files, task function, the loops";
  bindErrors(m);
  bindFeatures(m);
  bindLinkage(m);
  bindTask(m);
  bindTaskFunction(m);
  bindCommands(m);
}
