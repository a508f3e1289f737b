// Errors thrown across the public API of libfsdiff.
//
// Every error is one line of text that names the file (when there is one),
// the location inside it (a JSON path, an accessor index, ...) and what was
// expected. The CLI prints `what()` and maps the kind to its exit code:
// Usage -> 2, Input and Runtime -> 1.
#pragma once

#include <stdexcept>
#include <string>

namespace fsdiff {

class Error : public std::runtime_error {
  public:
    enum class Kind {
        Usage,    ///< the caller asked for something impossible (bad option value)
        Input,    ///< an input file is missing, malformed or inconsistent
        Runtime,  ///< anything else: output not writable, out of memory, ...
    };
    Error(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
    Kind kind() const { return kind_; }

  private:
    Kind kind_;
};

/// Thrown when a render was stopped through RenderControl::cancel.
class Cancelled : public std::runtime_error {
  public:
    Cancelled() : std::runtime_error("render cancelled") {}
};

}  // namespace fsdiff
