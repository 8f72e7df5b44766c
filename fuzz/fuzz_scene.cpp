// libFuzzer target: the scene reader as a whole (generator/scene.cpp: TOML, keys, values and the
// checks between them) and what `sok3gen --resolve` does with an accepted scene, whose text the C
// reader (apps/sok3/resolved.c) must then accept as it is (fuzz/README.md).
//
// The contract (docs/scene-format.md): any input is accepted or refused with scene_error, whose
// message names the file and is one line as sok3gen prints it. Any other exception would be
// sok3gen's "internal error" (status 1, not 2): it escapes from here, and libFuzzer reports it.
#include "escape.hpp"
#include "resolve.hpp"
#include "scene.hpp"
#include "third_party.hpp"

extern "C" {
#include "resolved.h"
}

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

const char *const k_path = "fuzz.toml";

// A refusal: "fuzz.toml" then ':' (the syntax errors' "FILE:LINE:COLUMN:") and a reason, with no
// control byte left once sok3gen's last guard (one_line) has passed over it.
void check_refusal(const sok3::scene_error &e)
{
    const std::string m = sok3::one_line(e.what());
    if (m.compare(0, std::strlen(k_path) + 1, std::string(k_path) + ":") != 0 || m.size() <= std::strlen(k_path) + 2)
        std::abort();
    for (char c : m)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    std::string text;
    try {
        const sok3::scene sc = sok3::parse_scene(k_path, std::string(reinterpret_cast<const char *>(data), size));
        text = sok3::resolved_scene(sc, std::string("sok3gen --resolve ") + k_path);
    } catch (const sok3::scene_error &e) {
        check_refusal(e);
        return 0;
    }
    // Every scene sok3gen resolves, `sok3 run` reads, unless a rule its exact values met fails once
    // they are rounded to double (I1 = I2 + 1e-20: the reader says "(in double)").
    resolved_scene rs;
    char message[1024];
    if (resolved_scene_parse(text.c_str(), "fuzz.resolved", &rs, message, sizeof message) != 0 &&
        std::strstr(message, "(in double)") == nullptr)
        std::abort();
    return 0;
}
