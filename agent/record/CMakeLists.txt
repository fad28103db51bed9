# Episode recording (`svc-agent eval ... --record FILE`): renders to an animated GIF through
# giflib (OpenCV 4.6 writes none) or a video through OpenCV's VideoWriter.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc videoio)
find_package(GIF 5 REQUIRED)

add_library(svc_record STATIC src/episode_recorder.cc src/gif_writer.cc)
add_library(svc::record ALIAS svc_record)
target_include_directories(svc_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# OpenCV and giflib stay out of the public header, so users link them only through this
# library (by path: imported targets would not be seen from the consumers' folders).
target_include_directories(svc_record PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(svc_record PRIVATE svc_vocabulary svc_warnings ${OpenCV_LIBS} ${GIF_LIBRARIES})
target_include_directories(svc_record PRIVATE ${GIF_INCLUDE_DIRS})
set_target_properties(svc_record PROPERTIES POSITION_INDEPENDENT_CODE ON)
