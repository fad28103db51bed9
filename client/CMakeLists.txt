# The C++ client library (svc::client): protocol v1 over a ZeroMQ DEALER socket, with
# deadlines and Lazy Pirate reconnects. Installable: find_package(svc_client) -> svc::client.
find_package(cppzmq REQUIRED)

add_library(svc_client STATIC
  src/client.cc
  src/batch_decode.cc
  src/response_reader.cc
  src/config_field.cc
  src/info.cc
  src/remote_vector_env.cc
)
add_library(svc::client ALIAS svc_client)
target_include_directories(svc_client PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(svc_client
  PUBLIC svc_proto svc_vocabulary
  PRIVATE cppzmq $<BUILD_INTERFACE:svc_warnings>)
set_target_properties(svc_client PROPERTIES EXPORT_NAME client POSITION_INDEPENDENT_CODE ON)

include(CMakePackageConfigHelpers)
set(SVC_CLIENT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/svc_client)
# Component "client": `cmake --install <build> --component client` installs just this.
install(TARGETS svc_client EXPORT svc_clientTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT client
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT client)
install(DIRECTORY include/svc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT client)
install(EXPORT svc_clientTargets NAMESPACE svc:: DESTINATION ${SVC_CLIENT_CMAKE_DIR}
  COMPONENT client)
configure_package_config_file(cmake/svc_clientConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/svc_clientConfig.cmake
  INSTALL_DESTINATION ${SVC_CLIENT_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/svc_clientConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/svc_clientConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/svc_clientConfigVersion.cmake
  DESTINATION ${SVC_CLIENT_CMAKE_DIR} COMPONENT client)

add_subdirectory(python)
