// When may a test skip for want of a renderer? Only when the renderer is really missing (the
// server's "no EGL renderer" answer, or no EGL context in-process), and never under
// CLEARFLOW_REQUIRE_RENDERER=1 (set by CI): there the same condition fails the test and prints
// the EGL error, so an EGL regression turns the suite red instead of into skips.
#pragma once

#include <cstdlib>
#include <string>
#include <string_view>

#include "gtest/gtest.h"

namespace clearflow::testing {

// The start of the server's message when it runs without a renderer (render_handler.cc,
// interact_handler.cc). Any other UNAVAILABLE (a draining server, a failed connection) is an error.
inline constexpr std::string_view kNoRendererMessage = "this server has no EGL renderer";

inline bool RendererRequired() {
  const char* v = std::getenv("CLEARFLOW_REQUIRE_RENDERER");
  return v != nullptr && std::string_view(v) == "1";
}

// True when `message` (a status message or a CLI's stderr: std::string, std::string_view or
// absl::string_view, which Debian's Abseil keeps distinct) says the server has no renderer.
template <class Text>
bool SaysNoRenderer(const Text& message) {
  return std::string_view(message.data(), message.size()).find(kNoRendererMessage) !=
         std::string_view::npos;
}

}  // namespace clearflow::testing

// Skips the current test for want of a renderer, or fails it when CLEARFLOW_REQUIRE_RENDERER=1.
// Usable in a test body or a fixture's SetUp (a fatal failure there skips the body).
#define CLEARFLOW_SKIP_WITHOUT_RENDERER(why)                                                   \
  do {                                                                                         \
    if (::clearflow::testing::RendererRequired()) {                                            \
      FAIL() << "CLEARFLOW_REQUIRE_RENDERER=1 but no renderer is available: " << (why);        \
    } else {                                                                                   \
      GTEST_SKIP() << "no renderer: " << (why);                                                \
    }                                                                                          \
  } while (0)
