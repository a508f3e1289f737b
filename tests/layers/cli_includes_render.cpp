// Must NOT compile: the CLI sees only the public API (include/fsdiff/) and
// its own folder, never a layer of the library (cmake/CheckLayers.cmake).
#include "render/scene_data.h"
