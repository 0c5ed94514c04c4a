// Errors inside the library. Everything that can go wrong throws
// lightopt::Error with a status and one line of text; only capi/ catches,
// turning it into an lo_status and the context's last-error message.
#pragma once

#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>

#include "lightopt.h"

namespace lightopt {

// A message that quotes a file (a huge data URI, the byte a parser stopped
// at) stays a readable line: longer ones keep their start and end.
inline constexpr size_t kMaxMessageBytes = 1024;

// text as one line of valid UTF-8 of at most kMaxMessageBytes: bytes that
// are not UTF-8 and control characters become \xHH, line breaks spaces.
// Callers of the C ABI decode messages (Python does), and a message that is
// not UTF-8 would fail them on the error itself.
std::string printableMessage(const std::string &text);

inline constexpr size_t kNoVertex = size_t(-1);

class Error : public std::runtime_error {
public:
    // vertex: the vertex the problem is at, when it is one, so that a caller
    // that knows where the vertices came from can say (see sceneFromFile).
    Error(lo_status status, const std::string &message, size_t vertex = kNoVertex)
        : std::runtime_error(printableMessage(message)), status_(status), vertex_(vertex) {}
    lo_status status() const { return status_; }
    size_t vertex() const { return vertex_; }

private:
    lo_status status_;
    size_t vertex_;
};

template <typename... Parts>
std::string joinParts(const Parts &...parts) {
    std::ostringstream text;
    (text << ... << parts);
    return text.str();
}

// Builds a message from any streamable pieces: fail(LO_ERROR_IO, "file ", p, " ...").
template <typename... Parts>
[[noreturn]] void fail(lo_status status, const Parts &...parts) {
    throw Error(status, joinParts(parts...));
}

// The same for a problem at one vertex.
template <typename... Parts>
[[noreturn]] void failAtVertex(lo_status status, size_t vertex, const Parts &...parts) {
    throw Error(status, joinParts(parts...), vertex);
}

}  // namespace lightopt
