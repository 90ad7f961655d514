# Only core/ is hot. The front ends spend no measurable time in their own code, so in
# Release everything here compiles at -O2 instead of -O3: a quarter less compile time for
# CLI11's and ImGui's code. (The tests stay at -O3: at -O2 GCC 12 reports false
# stringop-overflow and array-bounds errors in them.)
add_compile_options($<$<CONFIG:Release>:-O2>)

# What both front ends share: the CLI11 value checks of their command lines.
add_library(fs_app_common STATIC ${CMAKE_CURRENT_SOURCE_DIR}/common/validators.cpp)
target_link_libraries(fs_app_common PUBLIC CLI11::CLI11)
target_include_directories(fs_app_common PUBLIC ${CMAKE_SOURCE_DIR})

# flowstyle-cli: the command-line front end (core only).
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(flowstyle-cli ${CLI_SOURCES})
target_link_libraries(flowstyle-cli PRIVATE flowstyle_core fs_app_common)
# Data-parallel training under mpirun (app/cli/mpi_communicator.cpp); without MPI the CLI
# trains in one process and says so when an MPI launcher starts it.
if(FLOWSTYLE_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  target_link_libraries(flowstyle-cli PRIVATE MPI::MPI_C)
  target_compile_definitions(flowstyle-cli PRIVATE FLOWSTYLE_MPI=1)
endif()
# The shipped model's location (embed, transfer, eval, and info's NLL).
target_compile_definitions(flowstyle-cli PRIVATE FLOWSTYLE_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets")

if(FLOWSTYLE_GUI)
  # Dear ImGui's GLFW and OpenGL3 backends ship as sources in libimgui-dev.
  add_library(imgui_backends STATIC
    ${IMGUI_BACKENDS_DIR}/imgui_impl_glfw.cpp
    ${IMGUI_BACKENDS_DIR}/imgui_impl_opengl3.cpp)
  target_include_directories(imgui_backends SYSTEM PUBLIC /usr/include/imgui /usr/include/imgui/backends)
  target_link_libraries(imgui_backends PUBLIC PkgConfig::IMGUI PkgConfig::GLFW3 OpenGL::GL ${CMAKE_DL_LIBS})
  target_compile_options(imgui_backends PRIVATE -w)
  if(FLOWSTYLE_SANITIZE)
    # ImGui 1.86's bundled GL loader indexes past its proc array (harmless there, but
    # UBSan aborts); it is Debian's code, so it is built unsanitized.
    target_compile_options(imgui_backends PRIVATE -fno-sanitize=all)
  endif()

  # The editor's logic that needs neither GL nor ImGui (undo history, file-name labels, map
  # interpolation, the Style viewport's caption, slider edits, script parsing, the code cache,
  # settings, labels cut to a width, the training job, the motion the viewports draw):
  # a library of its own, so tests/gui's unit tests link it without a window.
  set(GUI_LOGIC_SOURCES clip_labels.cpp code_cache.cpp display_motion.cpp edit_history.cpp latent_directions.cpp panel_regions.cpp
    script.cpp style_map.cpp style_caption.cpp settings.cpp text_fit.cpp training_job.cpp)
  list(TRANSFORM GUI_LOGIC_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/gui/)
  add_library(fs_gui_logic STATIC ${GUI_LOGIC_SOURCES})
  target_link_libraries(fs_gui_logic PUBLIC flowstyle_core)

  file(GLOB GUI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui/*.cpp)
  list(REMOVE_ITEM GUI_SOURCES ${GUI_LOGIC_SOURCES})
  add_executable(flowstyle ${GUI_SOURCES})
  # The editor drives synthesis (core/style), so it links the whole core.
  target_link_libraries(flowstyle PRIVATE fs_gui_logic fs_app_common flowstyle_render flowstyle_core imgui_backends)
  target_compile_definitions(flowstyle PRIVATE FLOWSTYLE_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets")
endif()
