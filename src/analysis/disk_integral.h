// The integral of a lobe's g_xi over the unit disk of directions
// (DiskIntegral in fsdiff/pattern.h says how it is computed and what it is).
#pragma once

#include "diffraction/lobe.h"
#include "fsdiff/pattern.h"

namespace fsdiff::analysis {

/// int_{|xi|<1} g_xi d^2xi of `lobe`; all zero for the empty lobe.
DiskIntegral integrate_over_disk(const diffraction::Lobe& lobe);

}  // namespace fsdiff::analysis
