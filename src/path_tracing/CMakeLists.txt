target_sources(edubpt_lib PRIVATE path_tracer.cpp)
edubpt_chapter_program(path_tracing demo.cpp)
