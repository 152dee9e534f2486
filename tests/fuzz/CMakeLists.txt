# libFuzzer targets (configure with clang and -DMMPS_FUZZ=ON; bench/fuzz.sh does it). Not part of ctest.
foreach(target fuzzDictionary fuzzVtu)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE mmpsLib)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
