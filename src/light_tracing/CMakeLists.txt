target_sources(edubpt_lib PRIVATE light_tracer.cpp)
