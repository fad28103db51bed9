# The episode recorder's tests. GIFs are decoded by Pillow (check_gif.py) as an independent
# check of our encoder: OpenCV 4.6 cannot read GIF. Debian's /usr/bin/python3 has python3-pil;
# a pyenv python3 earlier on PATH may not, hence the explicit path.
if(NOT TARGET svc_record)
  return()
endif()
find_package(OpenCV 4 REQUIRED COMPONENTS core videoio)
find_program(SVC_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SVC_SYSTEM_PYTHON)
  message(STATUS "tests/agent/record: /usr/bin/python3 not found, episode recorder tests skipped")
  return()
endif()

add_executable(svc_record_tests record_test_util.cc gif_test.cc video_test.cc
  errors_test.cc)
target_compile_definitions(svc_record_tests PRIVATE
  SVC_RECORD_PYTHON="${SVC_SYSTEM_PYTHON}"
  SVC_RECORD_CHECK_GIF="${CMAKE_CURRENT_SOURCE_DIR}/check_gif.py")
target_include_directories(svc_record_tests PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(svc_record_tests PRIVATE svc_record ${OpenCV_LIBS} Catch2::Catch2WithMain
  svc_warnings)
svc_catch_tests(svc_record_tests TEST_PREFIX "record: ")
