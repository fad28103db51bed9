# The simulator: a pure library (no sockets, no logging, no global state) that the server,
# the tests and the benchmarks all use.
# PNG (map files, renders) through libpng: a server image needs no OpenCV.
find_package(PNG REQUIRED)

add_library(svc_sim STATIC
  src/config.cc
  src/map.cc
  src/paper_generator.cc
  src/rooms_generator.cc
  src/map_file.cc
  src/world.cc
  src/sensor.cc
  src/explored_map.cc
  src/block_grid.cc
  src/distance_field.cc
  src/compass.cc
  src/memory_observation.cc
  src/env.cc
  src/vector_env.cc
  src/render.cc
  src/png_codec.cc
)
add_library(svc::sim ALIAS svc_sim)
target_include_directories(svc_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The cell kinds' numbers, names and colours: generated from svc.proto, no protobuf linked.
target_link_libraries(svc_sim PUBLIC svc_vocabulary)
# By path, not PNG::PNG: an imported target is not seen from the consumers' folders, where a
# static library's dependencies are linked.
target_link_libraries(svc_sim PRIVATE svc_warnings ${PNG_LIBRARIES})
target_include_directories(svc_sim PRIVATE ${PNG_INCLUDE_DIRS})
# No fused multiply-add contraction: rewards and returns must be the same sums on every machine.
target_compile_options(svc_sim PRIVATE -ffp-contract=off)
set_target_properties(svc_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

find_package(CLI11 REQUIRED)
add_executable(svc-sim-demo demo/svc_sim_demo.cc)
target_link_libraries(svc-sim-demo PRIVATE svc_sim svc_warnings CLI11::CLI11)
install(TARGETS svc-sim-demo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
