# libFuzzer harnesses (configured with -DMEIHUA_FUZZ=ON and clang; `./run fuzz` does it
# in build-fuzz/). Every tests/fuzz/fuzz_<name>.cc defining LLVMFuzzerTestOneInput
# becomes the executable fuzz_<name>, linked with meihua_core and, when the first word
# of <name> names a library target meihua_<word> (fuzz_audio_wav -> meihua_audio), that
# too. Seeds are in corpus/<name>/, a dictionary in <name>.dict when there is one.
file(GLOB MEIHUA_FUZZERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cc)
foreach(f ${MEIHUA_FUZZERS})
  get_filename_component(name ${f} NAME_WE)
  add_executable(${name} ${f})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE meihua_core meihua_warnings)
  if(name MATCHES "^fuzz_([a-z0-9]+)")
    if(TARGET meihua_${CMAKE_MATCH_1} AND NOT CMAKE_MATCH_1 STREQUAL "core")
      target_link_libraries(${name} PRIVATE meihua_${CMAKE_MATCH_1})
    endif()
  endif()
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND MEIHUA_FUZZ_TARGETS ${name})
endforeach()
add_custom_target(fuzzers DEPENDS ${MEIHUA_FUZZ_TARGETS})
