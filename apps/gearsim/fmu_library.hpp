#pragma once
// the FMU's shared library (apps/fmu), compiled into the tool so gearsim fmu needs no file
// beside it; empty when the tool was built without the FMI 2.0 headers
#include <string>

namespace gearsim {
std::string FmuLibrary();
}
