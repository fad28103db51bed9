# The libFuzzer harness (clang only): scripts/fuzz.sh configures a build for it.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SVC_FUZZ needs clang: CXX=clang++ (see scripts/fuzz.sh)")
endif()
add_executable(server_fuzzer server_fuzzer.cc)
target_link_libraries(server_fuzzer PRIVATE svc_server_core svc_warnings)
target_link_options(server_fuzzer PRIVATE -fsanitize=fuzzer)
add_executable(make_corpus make_corpus.cc)
target_link_libraries(make_corpus PRIVATE svc_proto svc_warnings)
