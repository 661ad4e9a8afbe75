// Shared renderer for the golden tests (one EGL context per process) and golden-file handling.
#pragma once

#include <string>

#include "gtest/gtest.h"
#include "image_compare.h"
#include "server/render/renderer.h"
#include "tests/renderer_requirement.h"

namespace clearflow::golden {

// The process-wide renderer, or nullptr when no EGL / OpenGL 4.5 is available (tests then skip,
// or fail under CLEARFLOW_REQUIRE_RENDERER=1); SharedRendererError() says why it is missing.
render::Renderer* SharedRenderer();
const std::string& SharedRendererError();

#define CLEARFLOW_REQUIRE_RENDERER(r)                                                          \
  render::Renderer* r = ::clearflow::golden::SharedRenderer();                                  \
  if (r == nullptr)                                                                            \
  CLEARFLOW_SKIP_WITHOUT_RENDERER("no headless EGL / OpenGL 4.5 context: " +                    \
                                  ::clearflow::golden::SharedRendererError())

// Compares with tests/golden/images/<name>.png. On mismatch writes <name>_actual.png and
// <name>_diff.png under <build>/golden_failures/. CLEARFLOW_UPDATE_GOLDEN=1 rewrites the golden.
void ExpectMatchesGolden(const std::string& name, const render::Image& image, const Tolerance& tol = {});

}  // namespace clearflow::golden
