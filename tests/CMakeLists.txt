# One Catch2 executable per core module (tests/<module>/*.cpp -> test_<module>), each test
# case registered with CTest. Tests that need ../shared/data find it through
# FLOWSTYLE_SHARED_DATA and print a notice and skip when it is absent.
add_library(catch_main OBJECT catch_main.cpp)
target_link_libraries(catch_main PUBLIC Catch2::Catch2)

get_filename_component(FLOWSTYLE_SHARED_DIR ${CMAKE_SOURCE_DIR}/../shared ABSOLUTE)
set(FLOWSTYLE_SHARED_DIR ${FLOWSTYLE_SHARED_DIR} CACHE PATH "The read-only shared folder (data, bench, spec)")

include(Catch)
foreach(module common motion rig features flow train style analysis eval)
  file(GLOB MODULE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(MODULE_TESTS AND TARGET fs_${module})
    add_executable(test_${module} ${MODULE_TESTS} $<TARGET_OBJECTS:catch_main>)
    # Each module's tests link only that module (and what it depends on).
    target_link_libraries(test_${module} PRIVATE fs_${module} Catch2::Catch2)
    target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(test_${module} PRIVATE
      FLOWSTYLE_SHARED_DIR="${FLOWSTYLE_SHARED_DIR}"
      FLOWSTYLE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
      FLOWSTYLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    catch_discover_tests(test_${module} TEST_PREFIX "${module}: " PROPERTIES LABELS "unit;${module}")
  endif()
endforeach()

# The editor's logic that needs no window (settings, background jobs, the training job):
# test_gui, from tests/gui/*.cpp and those app/gui sources, linking the core only.
if(FLOWSTYLE_GUI)
  file(GLOB GUI_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui/*.cpp)
  add_executable(test_gui ${GUI_UNIT_TESTS} $<TARGET_OBJECTS:catch_main>
    ${CMAKE_SOURCE_DIR}/app/gui/settings.cpp
    ${CMAKE_SOURCE_DIR}/app/gui/training_job.cpp)
  target_link_libraries(test_gui PRIVATE flowstyle_core Catch2::Catch2)
  target_include_directories(test_gui PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
  target_compile_definitions(test_gui PRIVATE FLOWSTYLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  catch_discover_tests(test_gui TEST_PREFIX "gui: " PROPERTIES LABELS "unit;gui")
endif()

# End-to-end tests of the front ends: shell scripts tests/cli/*.sh and tests/gui/*.sh,
# each called with the bin dir, the shared dir and the source dir.
foreach(kind cli gui)
  if(kind STREQUAL gui AND NOT FLOWSTYLE_GUI)
    continue()
  endif()
  file(GLOB E2E CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/*.sh)
  foreach(script ${E2E})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME "${kind}: ${name}" COMMAND bash ${script} $<TARGET_FILE_DIR:flowstyle-cli> ${FLOWSTYLE_SHARED_DIR} ${CMAKE_SOURCE_DIR})
    set_tests_properties("${kind}: ${name}" PROPERTIES LABELS "e2e;${kind}")
  endforeach()
endforeach()
