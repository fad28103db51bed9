# svc's own getpid() (src/process_id.cc), linked into the programs that make round trips
# through libzmq: svc-server, svc-agent and agent_bench. An object library, so that the
# definition is part of each executable and replaces libc's for everything in it (libzmq
# included); never part of the client library, whose users keep libc's.
add_library(svc_process_id OBJECT src/process_id.cc)
target_link_libraries(svc_process_id PRIVATE Threads::Threads svc_warnings)
