#include "fsdiff/version.h"

namespace fsdiff {

const char* version_string() {
    return FSDIFF_VERSION;
}

}  // namespace fsdiff
