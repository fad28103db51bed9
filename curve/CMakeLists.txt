# CurveZMQ key files (svc::curve): generating, writing and reading the key pairs, public keys
# and authorized-keys lists that svc-server and every client share. Its own small library so
# the server reads key files without linking the client library.
find_package(cppzmq REQUIRED)

add_library(svc_curve STATIC src/keys.cc)
add_library(svc::curve ALIAS svc_curve)
target_include_directories(svc_curve PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(svc_curve PRIVATE cppzmq $<BUILD_INTERFACE:svc_warnings>)
set_target_properties(svc_curve PROPERTIES EXPORT_NAME curve POSITION_INDEPENDENT_CODE ON)

# Installed with the C++ client (`--component client`, find_package(svc_client) -> svc::curve),
# so client programs read the same files.
install(TARGETS svc_curve EXPORT svc_clientTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT client)
install(DIRECTORY include/svc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT client)
