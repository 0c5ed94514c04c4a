// Errors inside the library. Everything that can go wrong throws
// lightopt::Error with a status and one line of text; only capi/ catches,
// turning it into an lo_status and the context's last-error message.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

#include "lightopt.h"

namespace lightopt {

class Error : public std::runtime_error {
public:
    Error(lo_status status, const std::string &message)
        : std::runtime_error(message), status_(status) {}
    lo_status status() const { return status_; }

private:
    lo_status status_;
};

// Builds a message from any streamable pieces: fail(LO_ERROR_IO, "file ", p, " ...").
template <typename... Parts>
[[noreturn]] void fail(lo_status status, const Parts &...parts) {
    std::ostringstream text;
    (text << ... << parts);
    throw Error(status, text.str());
}

}  // namespace lightopt
