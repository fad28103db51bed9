# The Python client `svc_client`, a package of its own (pyproject.toml, setup.py):
#   pip install --no-build-isolation ./client/python
# In the build tree it is copied beside the generated protocol module (svc/v1/svc_pb2.py)
# into ${SVC_PYTHON_DIR} = <build>/python, so that
#   PYTHONPATH=<build>/python /usr/bin/python3 -c "from svc_client import SvcEnv"
# works straight from the build tree, with no pip and no install step.
file(GLOB SVC_CLIENT_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/svc_client/*.py)

set(SVC_CLIENT_PY_OUTPUTS "")
foreach(src IN LISTS SVC_CLIENT_PY_SOURCES)
  get_filename_component(name ${src} NAME)
  set(out ${SVC_PYTHON_DIR}/svc_client/${name})
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${out}
    DEPENDS ${src}
    COMMENT "Copying svc_client/${name} to ${SVC_PYTHON_DIR}"
    VERBATIM)
  list(APPEND SVC_CLIENT_PY_OUTPUTS ${out})
endforeach()

add_custom_target(svc_client_python ALL DEPENDS ${SVC_CLIENT_PY_OUTPUTS})
add_dependencies(svc_client_python svc_proto_python)

# `cmake --install` puts the package and the protocol module side by side. The default
# suits --prefix /usr on Debian (/usr/lib/python3/dist-packages is on Debian's sys.path);
# elsewhere set SVC_PYTHON_INSTALL_DIR or point PYTHONPATH at <prefix>/<that dir>.
set(SVC_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
  "Where cmake --install puts the svc_client package, relative to the prefix")
install(DIRECTORY ${SVC_PYTHON_DIR}/svc_client ${SVC_PYTHON_DIR}/svc
  DESTINATION ${SVC_PYTHON_INSTALL_DIR}
  COMPONENT python
  FILES_MATCHING PATTERN "*.py"
  PATTERN "__pycache__" EXCLUDE)

# The compiled reply reader (_reply_reader.c), loaded with ctypes by svc_client.compiled_reader:
# a plain shared object beside the package, no Python headers. Without it
# svc_client.reply_decoder walks the reply in Python and decodes the metrics with numpy.
enable_language(C)
add_library(svc_reply_reader MODULE svc_client/_reply_reader.c)
target_link_libraries(svc_reply_reader PRIVATE svc_warnings)
set_target_properties(svc_reply_reader PROPERTIES
  PREFIX "" OUTPUT_NAME "_reply_reader" SUFFIX ".so"
  C_STANDARD 11 C_STANDARD_REQUIRED ON
  LIBRARY_OUTPUT_DIRECTORY ${SVC_PYTHON_DIR}/svc_client)
# Never sanitized (SVC_SANITIZE adds its flags to every target of the tree): it is loaded into
# Debian's Python, which is not, and an ASan-built object there aborts the interpreter ("ASan
# runtime does not come first"). test_wire checks it against protobuf's parser either way.
set_target_properties(svc_reply_reader PROPERTIES COMPILE_OPTIONS "" LINK_OPTIONS "")
add_dependencies(svc_client_python svc_reply_reader)
install(TARGETS svc_reply_reader
  LIBRARY DESTINATION ${SVC_PYTHON_INSTALL_DIR}/svc_client
  COMPONENT python)
