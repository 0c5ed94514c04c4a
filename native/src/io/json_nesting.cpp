#include "io/json_nesting.h"

#include <cstring>

#include <nlohmann/json.hpp>

#include "error.h"
#include "io/input_limits.h"

namespace lightopt {

namespace {

using nlohmann::json;

// nlohmann's SAX parser keeps its nesting on the heap; this handler counts
// it and stops the parse at the first level past the limit.
class NestingCounter : public nlohmann::json_sax<json> {
public:
    bool too_deep = false;

    bool null() override { return true; }
    bool boolean(bool) override { return true; }
    bool number_integer(number_integer_t) override { return true; }
    bool number_unsigned(number_unsigned_t) override { return true; }
    bool number_float(number_float_t, const string_t &) override { return true; }
    bool string(string_t &) override { return true; }
    bool binary(binary_t &) override { return true; }
    bool key(string_t &) override { return true; }
    bool start_object(std::size_t) override { return enter(); }
    bool start_array(std::size_t) override { return enter(); }
    bool end_object() override { return leave(); }
    bool end_array() override { return leave(); }
    bool parse_error(std::size_t, const std::string &, const nlohmann::detail::exception &) override {
        return false;
    }

private:
    bool enter() {
        too_deep = ++depth_ > kMaxJsonNesting;
        return !too_deep;
    }
    bool leave() {
        --depth_;
        return true;
    }
    int depth_ = 0;
};

uint32_t little32(const uint8_t *bytes) {
    return uint32_t(bytes[0]) | uint32_t(bytes[1]) << 8 | uint32_t(bytes[2]) << 16 | uint32_t(bytes[3]) << 24;
}

}  // namespace

void checkJsonNesting(const char *text, size_t size, const std::string &name) {
    NestingCounter counter;
    json::sax_parse(text, text + size, &counter, nlohmann::detail::input_format_t::json, false);
    if (counter.too_deep)
        fail(LO_ERROR_IO, name, ": the JSON nests arrays and objects more than ", kMaxJsonNesting,
             " levels deep (glTF needs about 6)");
}

std::string_view glbJsonChunk(const uint8_t *data, size_t size) {
    constexpr size_t kHeader = 12, kChunkHeader = 8;
    constexpr uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
    if (size < kHeader + kChunkHeader || little32(data + kHeader + 4) != kJsonChunk) return {};
    const size_t length = little32(data + kHeader);
    if (length > size - kHeader - kChunkHeader) return {};
    return {reinterpret_cast<const char *>(data + kHeader + kChunkHeader), length};
}

}  // namespace lightopt
