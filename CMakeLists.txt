# liftvib: vertical vibration of traction lifts caused by the drive machine.
cmake_minimum_required(VERSION 3.18)
project(liftvib VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(LIFTVIB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LIFTVIB_TESTS "Build the test suite" ON)
option(LIFTVIB_BENCH "Build the benchmarks" ON)
option(LIFTVIB_FUZZ "Build the libFuzzer harnesses in fuzz/ (needs clang; see docs/limits.md)" OFF)

# Warnings are errors. -Wconversion is left out on purpose: numeric code converts
# between size_t, int and double constantly and the noise would hide real warnings.
set(LIFTVIB_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes
    -Wmissing-prototypes -Wundef -Wdouble-promotion -Werror)
if(CMAKE_C_COMPILER_ID STREQUAL "Clang")
  # glibc's NAN is a float constant; clang (unlike gcc) flags its promotion to double.
  list(APPEND LIFTVIB_WARNINGS -Wno-double-promotion)
  # glibc defines C11's CMPLX only for gcc >= 4.7; clang has the same builtin.
  add_compile_options("-DCMPLX(x,y)=__builtin_complex((double)(x),(double)(y))")
endif()
if(LIFTVIB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LIFTVIB_FUZZ)
  # Everything instrumented for coverage and the sanitizers; only the harnesses link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # gcc's warnings are the gate; clang warns differently (float NAN promoted to double).
  list(APPEND LIFTVIB_WARNINGS -Wno-error)
endif()
# POSIX 2008 and the glibc extras (M_PI, ...) on top of strict C11.
add_compile_definitions(_DEFAULT_SOURCE)

find_package(PkgConfig REQUIRED)
pkg_check_modules(DEPS REQUIRED IMPORTED_TARGET
  lapacke openblas fftw3 gsl yaml-0.1 plplot matio zlib)
find_library(SUNDIALS_CVODE sundials_cvode REQUIRED)
find_library(SUNDIALS_ARKODE sundials_arkode REQUIRED)
find_library(SUNDIALS_NVECSERIAL sundials_nvecserial REQUIRED)
find_library(MATH_LIB m REQUIRED)

# One library: every src/<module>/*.c belongs to it (see docs/architecture.md).
file(GLOB LIFTVIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*/*.c)
add_library(liftvib STATIC ${LIFTVIB_SOURCES})
# Hot element-wise loops run millions of times per travel: the vector
# kernels on the integrators' small state vectors (15-200 entries) and the
# DPM table's Hermite interpolation of all its quantities. GCC's -O2 (very
# cheap vectoriser cost model) leaves them scalar, as they would need a
# run-time alias check; let it vectorise them with the check. Element-wise
# operations only (no reductions are reassociated without -ffast-math), so
# the results are bit-identical (tests/test_nvector_fast.c).
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/core/nvector_fast.c
    ${PROJECT_SOURCE_DIR}/src/galerkin/table.c ${PROJECT_SOURCE_DIR}/src/galerkin/spline5.c PROPERTIES
    COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-ftree-loop-vectorize;-fvect-cost-model=dynamic>")
endif()
target_include_directories(liftvib
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_BINARY_DIR}/generated)
target_compile_options(liftvib PRIVATE ${LIFTVIB_WARNINGS})
target_link_libraries(liftvib PUBLIC PkgConfig::DEPS ${SUNDIALS_ARKODE} ${SUNDIALS_CVODE}
  ${SUNDIALS_NVECSERIAL} ${MATH_LIB})
# Design studies run cases on POSIX threads and, when MPI is found (Debian's
# Open MPI), across the ranks of mpirun (docs/study.md).
find_package(Threads REQUIRED)
target_link_libraries(liftvib PUBLIC Threads::Threads)
option(LIFTVIB_MPI "Share the cases of design studies among MPI ranks when MPI is found" ON)
if(LIFTVIB_MPI)
  find_package(MPI COMPONENTS C)
endif()
set(LIFTVIB_PC_LIBS_EXTRA "-lpthread")
if(LIFTVIB_MPI AND MPI_C_FOUND)
  target_link_libraries(liftvib PUBLIC MPI::MPI_C)
  foreach(lib ${MPI_C_LIBRARIES})
    string(APPEND LIFTVIB_PC_LIBS_EXTRA " ${lib}")
  endforeach()
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/study/mpi.c PROPERTIES
    COMPILE_DEFINITIONS LIFTVIB_HAVE_MPI=1)
  message(STATUS "liftvib: design studies with MPI (${MPI_C_LIBRARIES})")
else()
  message(STATUS "liftvib: design studies without MPI")
endif()
configure_file(cmake/version.h.in ${PROJECT_BINARY_DIR}/generated/liftvib_version.h @ONLY)

# The shared library libliftvib.so (the same objects, position-independent) for language
# bindings: the Python package in python/ loads it with ctypes. Not with the sanitizers or
# the fuzzer (an instrumented .so does not load into an uninstrumented interpreter).
if(LIFTVIB_SANITIZE OR LIFTVIB_FUZZ)
  set(LIFTVIB_SHARED_DEFAULT OFF)
else()
  set(LIFTVIB_SHARED_DEFAULT ON)
endif()
option(LIFTVIB_SHARED "Also build the shared library libliftvib.so (needed by the Python package)"
  ${LIFTVIB_SHARED_DEFAULT})
if(LIFTVIB_SHARED)
  set_target_properties(liftvib PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(liftvib_shared SHARED ${PROJECT_SOURCE_DIR}/cmake/shared.c)
  target_link_libraries(liftvib_shared PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,liftvib>")
  set_target_properties(liftvib_shared PROPERTIES OUTPUT_NAME liftvib
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
endif()

file(GLOB LIFTVIB_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/*.c)
add_executable(liftvib_cli ${LIFTVIB_CLI_SOURCES})
set_target_properties(liftvib_cli PROPERTIES OUTPUT_NAME liftvib)
target_include_directories(liftvib_cli PRIVATE ${PROJECT_SOURCE_DIR}/cli ${PROJECT_SOURCE_DIR}/src
  ${PROJECT_BINARY_DIR}/generated)
target_compile_options(liftvib_cli PRIVATE ${LIFTVIB_WARNINGS})
target_link_libraries(liftvib_cli PRIVATE liftvib)

include(GNUInstallDirs)
install(TARGETS liftvib liftvib_cli
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(LIFTVIB_SHARED)
  install(TARGETS liftvib_shared LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
install(DIRECTORY include/liftvib DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
configure_file(cmake/liftvib.pc.in ${PROJECT_BINARY_DIR}/liftvib.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/liftvib.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/liftvib/examples)

if(LIFTVIB_SHARED)
  add_subdirectory(python)
endif()
if(LIFTVIB_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LIFTVIB_BENCH)
  add_subdirectory(bench)
endif()
if(LIFTVIB_FUZZ)
  add_subdirectory(fuzz)
endif()
