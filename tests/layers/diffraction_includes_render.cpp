// Must NOT compile: the diffraction layer is below render and sees only
// core and include/fsdiff/ (docs/ARCHITECTURE.md). cmake/CheckLayers.cmake
// builds this file as part of the diffraction layer and expects the include
// to be missing.
#include "render/integrator.h"
