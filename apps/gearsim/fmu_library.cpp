// the FMU's shared library as bytes of the tool: the build's fmu/gearsim.so, included by the
// assembler (the build makes the library first and rebuilds this file when it changes)
#include "fmu_library.hpp"

#ifdef GEARSIM_FMU_LIBRARY
asm(".section .rodata\n"
    ".balign 16\n"
    ".global gearsim_fmu_library_begin\n"
    "gearsim_fmu_library_begin:\n"
    ".incbin \"" GEARSIM_FMU_LIBRARY "\"\n"
    ".global gearsim_fmu_library_end\n"
    "gearsim_fmu_library_end:\n"
    ".previous\n");
extern "C" const char gearsim_fmu_library_begin[], gearsim_fmu_library_end[];
#endif

namespace gearsim {
std::string FmuLibrary() {
#ifdef GEARSIM_FMU_LIBRARY
  return std::string(gearsim_fmu_library_begin, gearsim_fmu_library_end);
#else
  return {};
#endif
}
}  // namespace gearsim
