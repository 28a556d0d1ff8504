target_sources(edubpt_lib PRIVATE path_tracer.cpp four_paths.cpp)
edubpt_chapter_program(path_tracing demo.cpp)
