# Every dependency is a Debian package; a missing one stops configuration with the
# package to install (scripts/deps installs them all).
function(flowstyle_require found pkg what)
  if(NOT ${found})
    message(FATAL_ERROR "flowstyle: ${what} not found. Install the Debian package: apt-get install ${pkg}")
  endif()
endfunction()

find_package(Threads REQUIRED)

find_package(Eigen3 3.4 QUIET NO_MODULE)
flowstyle_require(Eigen3_FOUND libeigen3-dev "Eigen 3.4")

find_package(nlohmann_json 3 QUIET)
flowstyle_require(nlohmann_json_FOUND nlohmann-json3-dev "nlohmann JSON")

# flowstyle-cli's command line (header-only).
find_package(CLI11 2 QUIET CONFIG)
flowstyle_require(CLI11_FOUND libcli11-dev "CLI11")

if(FLOWSTYLE_GUI)
  find_package(OpenGL QUIET)
  flowstyle_require(OPENGL_FOUND "libgl-dev" "OpenGL (Mesa)")
  find_package(PkgConfig QUIET)
  flowstyle_require(PKG_CONFIG_FOUND pkg-config "pkg-config")
  pkg_check_modules(GLFW3 QUIET IMPORTED_TARGET glfw3>=3.3)
  flowstyle_require(GLFW3_FOUND libglfw3-dev "GLFW 3.3")
  pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
  flowstyle_require(IMGUI_FOUND libimgui-dev "Dear ImGui")
  find_package(glm QUIET)
  flowstyle_require(glm_FOUND libglm-dev "GLM")
  find_path(STB_IMAGE_WRITE_DIR stb_image_write.h PATH_SUFFIXES stb)
  flowstyle_require(STB_IMAGE_WRITE_DIR libstb-dev "stb_image_write.h")
  set(IMGUI_BACKENDS_DIR /usr/share/doc/libimgui-dev/examples/backends)
  if(NOT EXISTS ${IMGUI_BACKENDS_DIR}/imgui_impl_glfw.cpp)
    message(FATAL_ERROR "flowstyle: ImGui backends not found in ${IMGUI_BACKENDS_DIR}. Install: apt-get install libimgui-dev")
  endif()
endif()

if(BUILD_TESTING OR NOT DEFINED BUILD_TESTING)
  find_package(Catch2 2 QUIET)
  if(NOT Catch2_FOUND)
    message(FATAL_ERROR "flowstyle: Catch2 v2 not found. Install the Debian package: apt-get install catch2")
  endif()
endif()
