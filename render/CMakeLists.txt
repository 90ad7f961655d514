# flowstyle_render: OpenGL 3.3 drawing of skeletons, the floor grid, cameras and offscreen capture.
file(GLOB_RECURSE RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(flowstyle_render STATIC ${RENDER_SOURCES})
target_include_directories(flowstyle_render PUBLIC ${CMAKE_SOURCE_DIR} PRIVATE ${STB_IMAGE_WRITE_DIR})
target_compile_definitions(flowstyle_render PUBLIC GL_GLEXT_PROTOTYPES GLM_FORCE_RADIANS)
# render/ needs only core/common (errors, atomic writes): it draws positions, not rigs.
target_link_libraries(flowstyle_render PUBLIC fs_common OpenGL::GL glm::glm)
