# The wire protocol. protoc's output is generated at build time, never committed.
find_package(Protobuf REQUIRED)

add_library(svc_proto STATIC svc/v1/svc.proto)
set(SVC_PROTO_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${SVC_PROTO_GEN_DIR})
protobuf_generate(TARGET svc_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${SVC_PROTO_GEN_DIR})
target_include_directories(svc_proto PUBLIC
  $<BUILD_INTERFACE:${SVC_PROTO_GEN_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(svc_proto PUBLIC protobuf::libprotobuf)
set_target_properties(svc_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

# svc-agent's checkpoint files (svc/checkpoint/v1/checkpoint.proto), for the network library.
add_library(svc_checkpoint_proto STATIC svc/checkpoint/v1/checkpoint.proto)
protobuf_generate(TARGET svc_checkpoint_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${SVC_PROTO_GEN_DIR})
target_include_directories(svc_checkpoint_proto PUBLIC ${SVC_PROTO_GEN_DIR})
target_link_libraries(svc_checkpoint_proto PUBLIC protobuf::libprotobuf)

# The Python module goes to <build>/python beside the svc_client package.
set(SVC_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "")
file(MAKE_DIRECTORY ${SVC_PYTHON_DIR})
protobuf_generate(LANGUAGE python OUT_VAR SVC_PROTO_PY
  PROTOS ${CMAKE_CURRENT_SOURCE_DIR}/svc/v1/svc.proto
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${SVC_PYTHON_DIR})
add_custom_target(svc_proto_python ALL DEPENDS ${SVC_PROTO_PY})
# protoc needs its output folder; a build tree whose python/ was deleted gets it back.
add_custom_target(svc_python_dir COMMAND ${CMAKE_COMMAND} -E make_directory ${SVC_PYTHON_DIR})
add_dependencies(svc_proto_python svc_python_dir)

# Installed with the C++ client (whose headers include svc.pb.h), in its CMake package.
set_target_properties(svc_proto PROPERTIES EXPORT_NAME proto)
install(TARGETS svc_proto EXPORT svc_clientTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT client)
install(FILES ${SVC_PROTO_GEN_DIR}/svc/v1/svc.pb.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/svc/v1
  COMPONENT client)
install(FILES svc/v1/svc.proto DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/svc/v1 COMPONENT client)

# svc/v1/vocabulary.h: the metrics and cell kinds as X-macros, generated from svc.proto's
# descriptors, for code that must not depend on protobuf (the simulator) or wants them at
# compile time (the server's and client's batch columns, the client's Info).
add_executable(svc_vocabulary_gen vocabulary/vocabulary_gen.cc)
target_link_libraries(svc_vocabulary_gen PRIVATE svc_proto svc_warnings)
set(SVC_VOCABULARY_DIR ${CMAKE_CURRENT_BINARY_DIR}/vocabulary)
set(SVC_VOCABULARY_H ${SVC_VOCABULARY_DIR}/svc/v1/vocabulary.h)
file(MAKE_DIRECTORY ${SVC_VOCABULARY_DIR}/svc/v1)
add_custom_command(OUTPUT ${SVC_VOCABULARY_H}
  COMMAND svc_vocabulary_gen ${SVC_VOCABULARY_H}
  DEPENDS svc_vocabulary_gen
  COMMENT "Generating svc/v1/vocabulary.h from svc.proto's descriptors"
  VERBATIM)
add_custom_target(svc_vocabulary_h DEPENDS ${SVC_VOCABULARY_H})
add_library(svc_vocabulary INTERFACE)
target_include_directories(svc_vocabulary INTERFACE
  $<BUILD_INTERFACE:${SVC_VOCABULARY_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_dependencies(svc_vocabulary svc_vocabulary_h)
set_target_properties(svc_vocabulary PROPERTIES EXPORT_NAME vocabulary)
install(TARGETS svc_vocabulary EXPORT svc_clientTargets COMPONENT client)
install(FILES ${SVC_VOCABULARY_H} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/svc/v1 COMPONENT client)
