# Benchmarks print figures; they are not tests. Run: build/bench/liftvib_bench
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
if(BENCH_SOURCES)
  add_executable(liftvib_bench ${BENCH_SOURCES})
  target_include_directories(liftvib_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(liftvib_bench PRIVATE ${LIFTVIB_WARNINGS})
  target_link_libraries(liftvib_bench PRIVATE liftvib)
  target_compile_definitions(liftvib_bench PRIVATE LIFTVIB_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
