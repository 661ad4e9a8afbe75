# clearflow::render: headless EGL + OpenGL 4.5 core renderer (scene in, RGBA/PNG out).
# Knows nothing about gRPC or datasets; the server hands it plain scene data (common/math for the
# curve frames and tube meshes, common/view for the orbit camera).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(clearflow_render STATIC ${sources})
target_include_directories(clearflow_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(clearflow_render
    PUBLIC Eigen3::Eigen absl::status absl::statusor Threads::Threads clearflow::view clearflow::math
    PRIVATE clearflow::warnings clearflow::status absl::strings absl::str_format
            OpenGL::OpenGL OpenGL::EGL PNG::PNG ZLIB::ZLIB)
add_library(clearflow::render ALIAS clearflow_render)
