# Every tests/test_*.c is one cmocka executable; every tests/cli/*.sh one CLI test
# that receives the liftvib binary, the source dir and a scratch dir as arguments.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
file(GLOB UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.c)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_options(${name} PRIVATE ${LIFTVIB_WARNINGS})
  target_compile_definitions(${name} PRIVATE LIFTVIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LIFTVIB_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")
  target_link_libraries(${name} PRIVATE liftvib PkgConfig::CMOCKA)
  add_test(NAME ${name} COMMAND ${name})
endforeach()
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/scratch)
# test_plot reads the pixels of a heat map back (libpng)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
target_link_libraries(test_plot PRIVATE PkgConfig::PNG)

file(GLOB CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli_${name} COMMAND bash ${script} $<TARGET_FILE:liftvib_cli>
    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/scratch/cli_${name})
endforeach()

# Under the sanitizers every test (unit and CLI) runs with leak detection, third-party
# font caches suppressed (tests/lsan.supp), and stops at the first UB report.
if(LIFTVIB_SANITIZE)
  get_property(all_tests DIRECTORY PROPERTY TESTS)
  set_tests_properties(${all_tests} PROPERTIES ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()

# The Python binding (python/, docs/python.md) against the CLI, with Debian's interpreter;
# skipped when it or numpy is missing, and in builds without the shared library.
if(LIFTVIB_SHARED)
  foreach(mode test tour)
    add_test(NAME python_${mode} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/run.sh ${mode}
      ${LIFTVIB_PYTHON_EXECUTABLE} ${LIFTVIB_PYTHON_BUILD_DIR} $<TARGET_FILE:liftvib_cli>
      ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/scratch/python_${mode})
    set_tests_properties(python_${mode} PROPERTIES SKIP_RETURN_CODE 77)
  endforeach()
endif()
