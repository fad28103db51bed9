# svc-server: the simulator served over ZeroMQ with protocol v1. Everything but the socket
# loop is the library svc_server_core, so tests and fuzzers drive it in-process. The socket
# loop's own headers (socket thread, workers, CURVE, metrics over HTTP) sit beside its sources
# in src/, not in include/: no test, benchmark or fuzzer builds against them, and keeping them
# out of the library's public include path keeps them from becoming its interface by accident.
find_package(cppzmq REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)

add_library(svc_server_core STATIC
  src/limits.cc
  src/env_config.cc
  src/batch_encoder.cc
  src/batch_wire.cc
  src/worker_pool.cc
  src/handle_table.cc
  src/map_size_guard.cc
  src/reply.cc
  src/request_cost.cc
  src/request_metrics.cc
  src/metrics_page.cc
  src/server_core.cc
)
add_library(svc::server_core ALIAS svc_server_core)
target_include_directories(svc_server_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(svc_server_core
  PUBLIC svc_sim svc_proto spdlog::spdlog Threads::Threads
  PRIVATE svc_warnings)
target_compile_definitions(svc_server_core PRIVATE SVC_VERSION="${PROJECT_VERSION}")

add_executable(svc-server src/main.cc src/curve_auth.cc src/socket_loop.cc src/client_queues.cc
                          src/request_workers.cc src/reply_message.cc
                          src/metrics_server.cc src/http_request.cc)
target_link_libraries(svc-server PRIVATE svc_server_core svc_curve svc_process_id cppzmq CLI11::CLI11
                                         svc_warnings)
install(TARGETS svc-server RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT server)

# Starts a svc-server as a child process on a free loopback port, and fetches its metrics:
# for tests and benchmarks.
add_library(svc_server_process STATIC testing/server_process.cc testing/http_get.cc)
target_include_directories(svc_server_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testing)
target_link_libraries(svc_server_process PUBLIC svc_proto cppzmq PRIVATE svc_warnings)
