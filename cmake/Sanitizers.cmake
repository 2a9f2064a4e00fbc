# ISIM_SANITIZE (top-level CMakeLists.txt): build every target of the project with the listed
# sanitizers, e.g. -DISIM_SANITIZE=address,undefined (what the "asan" preset and .ci/run use).
# Compile and link flags are added globally, before any target is defined, so the libraries,
# the CLI, the tests and the test plug-ins (MODULE libraries) are all instrumented alike.
#   -O1 -g1                      fast enough to run the suite; line tables (file:line in the
#                                reports) build in about half the time of full -g
#   -fno-omit-frame-pointer      full stacks from ASan's fast unwinder
#   -fno-sanitize-recover=all    the first UBSan finding aborts the process, so the test fails
#   float-cast-overflow          not part of GCC's -fsanitize=undefined: out-of-range
#                                float -> integer conversions are UB we want to see
# UBSan's vptr check stays on: the TorchScript tests call into uninstrumented LibTorch through
# polymorphic types and it reports nothing there.
# The "asan" preset (CMakePresets.json) builds Debug, so assert() and Eigen's index checks are on
# too, and sets the runtime options (ASAN_OPTIONS, UBSAN_OPTIONS, LSAN_OPTIONS) for the build and
# the tests: leak checking on, with .ci/lsan.supp for third-party libraries (never project code).
set(_isim_san "${ISIM_SANITIZE}")
if(_isim_san MATCHES "undefined")
  string(APPEND _isim_san ",float-cast-overflow")
endif()
set(ISIM_SANITIZE_FLAGS -fsanitize=${_isim_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
add_compile_options(${ISIM_SANITIZE_FLAGS} -O1 -g1)
add_link_options(${ISIM_SANITIZE_FLAGS})
message(STATUS "InterceptSim: sanitizers ${_isim_san} (ISIM_SANITIZE=${ISIM_SANITIZE})")
# Instrumented test executables start slowly (test_render_gl loads Mesa's LLVM: ~2 s under ASan,
# more on a busy machine), and gtest_discover_tests' 5 s limit then fails the build. List their
# tests when ctest starts instead of after each link.
set(CMAKE_GTEST_DISCOVER_TESTS_DISCOVERY_MODE PRE_TEST)

# Every executable gets tests/support/keep_libraries_loaded.c (why: see that file), exported so the
# libraries Mesa loads at run time bind to it. Called at the end of the top-level CMakeLists.txt.
add_library(isim_keep_libraries_loaded OBJECT ${PROJECT_SOURCE_DIR}/tests/support/keep_libraries_loaded.c)
function(isim_sanitize_executables dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t ${targets})
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE")
      target_link_libraries(${t} PRIVATE isim_keep_libraries_loaded ${CMAKE_DL_LIBS})
      target_link_options(${t} PRIVATE LINKER:--export-dynamic-symbol=dlclose)
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(d ${subdirs})
    isim_sanitize_executables(${d})
  endforeach()
endfunction()
