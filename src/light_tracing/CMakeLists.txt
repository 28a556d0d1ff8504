target_sources(edubpt_lib PRIVATE light_tracer.cpp)
edubpt_chapter_program(light_tracing demo.cpp)
