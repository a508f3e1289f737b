// fsdiff version, available to programs that link libfsdiff.
#pragma once

namespace fsdiff {

/// Semantic version of libfsdiff, e.g. "0.1.0".
const char* version_string();

}  // namespace fsdiff
