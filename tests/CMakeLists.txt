# One Catch2 executable per core module (tests/<module>/*.cpp -> test_<module>), each test
# case registered with CTest. Tests that need ../shared/data find it through
# FLOWSTYLE_SHARED_DATA and print a notice and skip when it is absent.
add_library(catch_main OBJECT catch_main.cpp)
target_link_libraries(catch_main PUBLIC Catch2::Catch2)
# Catch2's own implementation is not code under test and not hot: -O1 and no sanitizer
# (its compile: 36 s at -O3 -> 13 s; 92 s under ASan+UBSan -> 22 s).
target_compile_options(catch_main PRIVATE -O1 $<$<BOOL:${FLOWSTYLE_SANITIZE}>:-fno-sanitize=all>)

get_filename_component(FLOWSTYLE_SHARED_DIR ${CMAKE_SOURCE_DIR}/../shared ABSOLUTE)
set(FLOWSTYLE_SHARED_DIR ${FLOWSTYLE_SHARED_DIR} CACHE PATH "The read-only shared folder (data, bench, spec)")

include(Catch)
# CTest cuts a discovered name at ';' (a list separator): such a case would be listed under
# half its name and never run. Refuse it at configure time, naming the file.
file(GLOB_RECURSE ALL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${ALL_TEST_SOURCES})
  file(STRINGS ${src} semicolon_names REGEX "TEST_CASE\\(\"[^\"]*;")
  if(semicolon_names)
    message(FATAL_ERROR "${src}: a TEST_CASE name contains ';', which CTest would cut there: ${semicolon_names}")
  endif()
endforeach()

# What every test executable shares: the paths it finds data by, and one precompiled
# tests/test_pch.h per build tree, made by the first test executable and reused by the
# others (GCC takes it only where the definitions match): it saves about 3 s of each test
# translation unit's compile, in the Release and the sanitizer tree alike.
function(flowstyle_test_target target)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    FLOWSTYLE_SHARED_DIR="${FLOWSTYLE_SHARED_DIR}"
    FLOWSTYLE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    FLOWSTYLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_options(${target} PRIVATE -Winvalid-pch)   # a header GCC cannot use is an error, not a slow build
  # Under the sanitizers the tests' own code gets AddressSanitizer only: UBSan's checks on
  # Catch2's macros and Eigen's templates cost 2.5x the compile time (flow_test.cpp 32 s ->
  # 14 s), and the code under test, core/, keeps both.
  if(FLOWSTYLE_SANITIZE)
    target_compile_options(${target} PRIVATE -fno-sanitize=undefined)
  endif()
  get_property(owner GLOBAL PROPERTY FLOWSTYLE_TEST_PCH_OWNER)
  if(owner)
    target_precompile_headers(${target} REUSE_FROM ${owner})
  else()
    target_precompile_headers(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test_pch.h)
    set_property(GLOBAL PROPERTY FLOWSTYLE_TEST_PCH_OWNER ${target})
  endif()
endfunction()

# Every unit-test executable, for builds that run only those (the sanitizer build).
add_custom_target(unit_tests)
foreach(module common motion rig features flow train style analysis eval)
  file(GLOB MODULE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(MODULE_TESTS AND TARGET fs_${module})
    add_executable(test_${module} ${MODULE_TESTS} $<TARGET_OBJECTS:catch_main>)
    flowstyle_test_target(test_${module})
    # Each module's tests link only that module (and what it depends on).
    target_link_libraries(test_${module} PRIVATE fs_${module} Catch2::Catch2)
    catch_discover_tests(test_${module} TEST_PREFIX "${module}: " PROPERTIES LABELS "unit;${module}")
    add_dependencies(unit_tests test_${module})
  endif()
endforeach()

# render/'s window-free logic (tests/render/*_test.cpp): no GL context is made.
if(TARGET flowstyle_render)
  file(GLOB RENDER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*_test.cpp)
  add_executable(test_render ${RENDER_TESTS} $<TARGET_OBJECTS:catch_main>)
  flowstyle_test_target(test_render)
  target_link_libraries(test_render PRIVATE flowstyle_render Catch2::Catch2)
  catch_discover_tests(test_render TEST_PREFIX "render: " PROPERTIES LABELS "unit;render")
  add_dependencies(unit_tests test_render)
endif()

# The flow's row kernels dispatch at run time (core/flow/isa.h), so on an AVX-512 CPU the
# tests above run the AVX-512 kernels and the packed training rows; these run the kernel,
# thread-determinism and golden tests once more on the AVX2 path, as an AVX2-only CPU would.
if(TARGET test_flow)
  add_test(NAME "flow: [FLOWSTYLE_ISA=avx2] kernels, threads, golden"
           COMMAND test_flow "[kernels],[threads],[golden],[isa]")
  set_tests_properties("flow: [FLOWSTYLE_ISA=avx2] kernels, threads, golden" PROPERTIES
                       ENVIRONMENT FLOWSTYLE_ISA=avx2 LABELS "unit;flow")
  find_program(NM_PROGRAM nm)
  if(NM_PROGRAM)
    add_test(NAME "flow: the AVX-512 kernel object shares no symbol"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/flow/avx512_object_symbols.sh $<TARGET_FILE:fs_flow>)
    set_tests_properties("flow: the AVX-512 kernel object shares no symbol" PROPERTIES LABELS "unit;flow")
  endif()
endif()

# The editor's window-free logic (app/CMakeLists.txt's fs_gui_logic: undo history, labels,
# map, script parsing, code cache, settings, background jobs, the training job):
# tests/gui/*_test.cpp, linking that library and the core only.
if(TARGET fs_gui_logic)
  file(GLOB GUI_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui/*_test.cpp)
  add_executable(test_gui ${GUI_UNIT_TESTS} $<TARGET_OBJECTS:catch_main>)
  flowstyle_test_target(test_gui)
  target_link_libraries(test_gui PRIVATE fs_gui_logic Catch2::Catch2)
  catch_discover_tests(test_gui TEST_PREFIX "gui: " PROPERTIES LABELS "unit;gui")
  add_dependencies(unit_tests test_gui)
  # The malformed BVH corpus (motion/bvh_malformed_cases.h) as files, for the GUI's
  # scripted-load test (tests/gui/malformed_load.sh); lands in bin/ beside the apps.
  add_executable(write_malformed_corpus gui/write_malformed_corpus.cpp)
  target_include_directories(write_malformed_corpus PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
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
