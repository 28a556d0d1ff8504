target_sources(edubpt_lib PRIVATE path_tracer.cpp)
