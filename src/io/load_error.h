// One-line input errors: "FILE: LOCATION: what was expected, what was found".
#pragma once

#include <string>

#include "fsdiff/error.h"

namespace fsdiff {

[[noreturn]] inline void throw_input_error(const std::string& file, const std::string& location,
                                           const std::string& message) {
    std::string text = file;
    if (!location.empty())
        text += ": " + location;
    text += ": " + message;
    // Messages from libraries may span lines; an error stays one line.
    for (char& c : text)
        if (c == '\n' || c == '\r')
            c = ' ';
    throw Error(Error::Kind::Input, text);
}

}  // namespace fsdiff
