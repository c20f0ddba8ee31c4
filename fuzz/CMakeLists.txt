# libFuzzer harnesses (clang): one executable per loader, fuzz_<name>, corpus in corpus/<name>.
foreach(name installation map csv uff mat study)
  add_executable(fuzz_${name} fuzz_${name}.c)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(fuzz_${name} PRIVATE ${LIFTVIB_WARNINGS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE liftvib)
endforeach()
