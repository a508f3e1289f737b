// Must compile: render may include the layers below it. The control case
// of cmake/CheckLayers.cmake, so that its failing case fails for the
// reason it tests and not because the probe itself is broken.
#include "core/math.h"
#include "diffraction/lobe.h"
#include "geometry/footprint_query.h"
#include "render/integrator.h"
#include "shaders/bsdf.h"
